// cubist-view: draw a .cubist asset in a window, or headless into a PNG.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"
#include "cubist/runtime/view.h"
#include "displacement_textures.h"
#include "patch_mesh.h"

namespace {

struct Arguments {
  std::string asset;
  bool headless = false;
  std::string output;
  bool listDevices = false;
  bool validate = false;
  std::optional<uint32_t> width, height;
  std::optional<uint64_t> frames;
  std::string screenshot;
  bool noOverlay = false;
  std::string color = "shaded";
  std::string spacing = "fractional-odd";
  std::optional<float> tess;
  std::vector<std::string> morph;
  bool bench = false;
  bool memory = false;
  bool stats = false;
  bool benchScene = false;
  std::string reference;
  std::string benchImages;
  double lodTau = cubist::runtime::SceneBenchOptions{}.lodTauPixels;
  std::vector<uint32_t> benchLevels = {4, 8, 16, 32};
  uint32_t benchFrames = 15;
  cubist::runtime::RenderOptions render;
  cubist::runtime::GpuOptions gpu;
};

// What is drawn and from where.
void defineViewOptions(CLI::App& app, Arguments& a) {
  app.add_option("asset", a.asset, "the .cubist asset to draw");
  app.add_flag("--headless", a.headless, "render one image offscreen instead of opening a window");
  app.add_option("-o,--output", a.output, "PNG to write (with --headless)");
  app.add_option("--width", a.width, "image or window width (default 512 headless, 1024 windowed)");
  app.add_option("--height", a.height, "image or window height (default 512 headless, 768 windowed)");
  app.add_option("--azimuth", a.render.azimuthDegrees, "camera azimuth around +Y in degrees")->capture_default_str();
  app.add_option("--elevation", a.render.elevationDegrees, "camera elevation in degrees")
      ->check(CLI::Range(-90.0f, 90.0f))
      ->capture_default_str();
  app.add_option("--distance", a.render.distance, "camera distance from the centre (default: frame the object)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--wireframe", a.render.wireframe,
               "overlay the edges of the tessellated triangles (with --base: of the base quads)");
  app.add_option("--color", a.color,
                 "shaded, patches (one colour per polycube square), irregular (per base face by its number "
                 "of extraordinary corners), normals, or the bake's heat maps: angle (angle distortion), area "
                 "(area distortion), distance (to the input mesh), on fixed scales with a legend; or paint (the "
                 "asset's painted colour, cubist-paint)")
      ->check(CLI::IsMember({"shaded", "patches", "irregular", "normals", "angle", "area", "distance", "paint"}))
      ->capture_default_str();
  app.add_flag("--base", a.render.base, "draw the flat base quads instead of the tessellated ACC surface");
  app.add_option("--tess", a.tess, "uniform tessellation level 1..64 (default: from each edge's length on screen)")
      ->check(CLI::Range(1.0f, 64.0f));
  app.add_option("--pixels-per-edge", a.render.tess.pixelsPerSegment,
                 "target length on screen of a tessellated triangle's edge in pixels, without --tess")
      ->check(CLI::Range(1.0f, 1000.0f))
      ->capture_default_str();
  app.add_flag("!--no-cull", a.render.tess.cull,
               "tessellate every patch, also those outside the view or facing wholly away");
  app.add_flag("!--no-far-field", a.render.tess.uniformFarField,
               "always tessellate, also where no patch asks for more than 4 segments an edge (by default the "
               "surface is then drawn pre-tessellated at a uniform level 1, 2 or 4)");
  app.add_option("--displacement-scale", a.render.displacementScale,
                 "scale of the asset's displacement on the ACC surface (0: the bare ACC surface)")
      ->capture_default_str();
  app.add_option("--morph", a.morph,
                 "NAME=W: blend the asset's morph target NAME with weight W (repeatable, up to 4): the "
                 "displacement becomes (1 - sum W) D + sum W_i B_i, each W_i scaled by the target's painted "
                 "per-texel weights where it has them")
      ->take_all();
  app.add_flag("!--no-displacement", a.render.displacement,
               "draw the bare ACC surface, without the asset's displacement");
  app.add_option("--vertex-budget", a.render.tess.vertexBudget,
                 "evaluated vertices one patch draw call may emit (draws are split to stay within it)")
      ->check(CLI::Range(256u, 32768u))
      ->capture_default_str();
  app.add_option("--spacing", a.spacing, "tessellation spacing: fractional-odd or equal")
      ->check(CLI::IsMember({"fractional-odd", "equal"}))
      ->capture_default_str();
}

// The measurements: frame rates, the scene benchmark, the device bytes.
void defineBenchOptions(CLI::App& app, Arguments& a) {
  app.add_flag("--bench", a.bench,
               "print a Markdown table of frame rates at tessellation levels 4, 8, 16, 32 (ACC, bilinear "
               "patches, pre-tessellated mesh; default 1280x720) and exit");
  app.add_option("--bench-levels", a.benchLevels, "the uniform levels --bench measures")
      ->delimiter(',')
      ->check(CLI::Range(1u, 64u))
      ->capture_default_str();
  app.add_option("--bench-frames", a.benchFrames,
                 "timed frames per variant and level for --bench (per variant and distance for --bench-scene)")
      ->check(CLI::Range(1u, 1000u))
      ->capture_default_str();
  app.add_flag("--stats", a.stats,
               "with --headless: print what the frame drew as JSON (patches, culled, the device's counts of "
               "evaluated vertices and triangles, device bytes)");
  app.add_flag("--bench-scene", a.benchScene,
               "print a Markdown table comparing the asset as the view draws it (adaptive levels, displacement) "
               "with its input mesh drawn whole and through a meshoptimizer LOD chain (--reference), with the input's "
               "bounding sphere spanning 100%, 30% and 10% of the frame height (default 1280x720): fps, triangles, "
               "device memory, and each frame's difference from the whole mesh's; then exit");
  app.add_option("--reference", a.reference,
                 "for --bench-scene: the folder cubist-mesh-reference --write-levels wrote for the asset's input mesh")
      ->type_name("DIR");
  app.add_option("--bench-images", a.benchImages,
                 "for --bench-scene: also write each distance's Cubist, mesh and LOD frames into DIR as PNG")
      ->type_name("DIR");
  app.add_option("--lod-tau", a.lodTau,
                 "for --bench-scene: the LOD chain's level is the coarsest whose Hausdorff distance to the input, "
                 "projected at the model's centre, is at most this many pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--memory", a.memory,
               "print the bytes the ACC surface puts on the device (control points, patch records, tiles, texels) "
               "as JSON, then exit; needs no GPU");
}

void defineDeviceOptions(CLI::App& app, Arguments& a) {
  app.add_option("--device", a.gpu.device, "Vulkan device: index or name substring (see --list-devices)");
  app.add_flag("--list-devices", a.listDevices, "print the Vulkan devices and exit");
  app.add_flag("--validate", a.validate,
               "enable Vulkan validation (also CUBIST_VALIDATION=1); any message fails the run");
  app.add_flag("--no-overlay", a.noOverlay, "open the window with the statistics overlay hidden (S shows it)");
  // For tests: run the windowed path for a fixed number of presented frames, and write the
  // last one as presented (overlay included) to a PNG.
  app.add_option("--frames", a.frames)->group("")->check(CLI::PositiveNumber);
  app.add_option("--screenshot", a.screenshot)->group("");
}

void defineOptions(CLI::App& app, Arguments& a) {
  defineViewOptions(app, a);
  defineBenchOptions(app, a);
  defineDeviceOptions(app, a);
}

// NAME=W pairs of --morph.
void parseMorphWeights(Arguments& a) {
  for (const std::string& entry : a.morph) {
    const std::size_t equals = entry.rfind('=');
    std::size_t used = 0;
    float weight = 0.0f;
    bool parsed = false;
    if (equals != std::string::npos && equals > 0 && equals + 1 < entry.size()) {
      try {
        weight = std::stof(entry.substr(equals + 1), &used);
        parsed = used == entry.size() - equals - 1 && std::isfinite(weight);
      } catch (const std::exception&) {
        parsed = false;
      }
    }
    if (!parsed)
      throw cubist::InputError("--morph " + entry + ": expected NAME=WEIGHT with a finite number, e.g. --morph smile=0.5");
    a.render.morph.push_back({entry.substr(0, equals), weight});
  }
}

// The flags into RenderOptions, every combination that cannot run refused before the asset is read.
void resolveArguments(Arguments& a) {
  if (a.asset.empty()) throw cubist::InputError("no asset given; usage: cubist-view ASSET [--headless -o out.png]");
  if (a.headless && a.output.empty()) throw cubist::InputError("--headless needs -o out.png");
  if (!a.headless && !a.output.empty()) throw cubist::InputError("-o is for --headless rendering");
  if (a.stats && !a.headless) throw cubist::InputError("--stats is for --headless rendering (the window shows them)");
  if (!a.screenshot.empty() && a.headless)
    throw cubist::InputError("--screenshot is for the window; --headless writes its image with -o");
  if (!a.screenshot.empty() && !a.frames)
    throw cubist::InputError("--screenshot writes the last of --frames N frames; give --frames");
  using cubist::runtime::ColorMode;
  a.render.color = a.color == "patches"     ? ColorMode::Patches
                   : a.color == "irregular" ? ColorMode::Irregular
                   : a.color == "normals"   ? ColorMode::Normals
                   : a.color == "angle"     ? ColorMode::Angle
                   : a.color == "area"      ? ColorMode::Area
                   : a.color == "distance"  ? ColorMode::Distance
                   : a.color == "paint"     ? ColorMode::Paint
                                            : ColorMode::Shaded;
  if (cubist::runtime::isTexelColor(a.render.color) && a.render.base)
    throw cubist::InputError("--color " + a.color + " colours the ACC surface by its texels; drop --base");
  a.render.tess.spacing =
      a.spacing == "equal" ? cubist::runtime::TessSpacing::Equal : cubist::runtime::TessSpacing::FractionalOdd;
  a.render.tess.uniformLevel = a.tess;
  a.render.width = a.width.value_or(a.headless ? 512 : 1024);
  a.render.height = a.height.value_or(a.headless ? 512 : 768);
  parseMorphWeights(a);
}

// --memory: the buffers PatchRenderer uploads, from the same data.
void printMemory(const cubist::Asset& asset, const cubist::vk::MorphSelection& morphs) {
  const cubist::runtime::PatchMesh mesh = cubist::runtime::buildPatchMesh(asset);
  const std::size_t points = mesh.points.size() * sizeof(mesh.points[0]);
  const std::size_t records = mesh.records.size() * sizeof(mesh.records[0]);
  const std::size_t tiles = asset.displacement ? 4 * asset.displacement->tiles.size() : 0;
  const std::size_t texels =
      asset.displacement ? 4 * cubist::vk::texelWords(&*asset.displacement, morphs.targets, nullptr,
                                                        asset.paint ? &*asset.paint : nullptr).size()
                         : 0;
  std::cout << "{\"control_points\": " << points << ", \"patch_records\": " << records << ", \"tiles\": " << tiles
            << ", \"texels\": " << texels << ", \"total\": " << points + records + tiles + texels << "}\n";
}

void runSceneBench(const cubist::Asset& asset, const Arguments& a) {
  if (a.bench || a.headless || !a.output.empty())
    throw cubist::InputError("--bench-scene renders offscreen on its own; drop --bench, --headless and -o");
  if (a.reference.empty())
    throw cubist::InputError("--bench-scene needs --reference DIR (from cubist-mesh-reference --write-levels DIR)");
  if (!a.morph.empty()) throw cubist::InputError("--bench-scene draws the asset without morph targets; drop --morph");
  cubist::runtime::SceneBenchOptions scene;
  scene.reference = a.reference;
  scene.width = a.width.value_or(scene.width);
  scene.height = a.height.value_or(scene.height);
  scene.lodTauPixels = a.lodTau;
  scene.timedFrames = a.benchFrames;
  if (!a.benchImages.empty()) scene.imagesDir = a.benchImages;
  cubist::runtime::runSceneBenchmark(asset, a.asset, a.render, scene, a.gpu, std::cout);
}

void runBench(const cubist::Asset& asset, const Arguments& a) {
  if (a.headless || !a.output.empty()) throw cubist::InputError("--bench renders offscreen; drop --headless and -o");
  cubist::runtime::BenchOptions bench;
  bench.width = a.width.value_or(bench.width);
  bench.height = a.height.value_or(bench.height);
  bench.azimuthDegrees = a.render.azimuthDegrees;
  bench.elevationDegrees = a.render.elevationDegrees;
  bench.vertexBudget = a.render.tess.vertexBudget;
  bench.levels = a.benchLevels;
  bench.timedFrames = a.benchFrames;
  cubist::runtime::runBenchmark(asset, bench, a.gpu, std::cout);
}

int run(Arguments& a, cubist::runtime::ValidationLog& log) {
  const char* env = std::getenv("CUBIST_VALIDATION");
  a.gpu.validation = a.validate || (env && std::string(env) == "1");
  a.gpu.log = &log;
  if (a.listDevices) {
    cubist::runtime::listDevices(std::cout, a.gpu);
    return 0;
  }
  resolveArguments(a);
  cubist::Asset asset = cubist::readAsset(a.asset);
  if (cubist::runtime::isHeatColor(a.render.color) && !asset.heatMaps)
    throw cubist::InputError(a.asset + ": has no heat maps (baked before them, or with --no-heat-maps); bake it again "
                                       "without --no-heat-maps to colour it by " + a.color);
  if (a.render.color == cubist::runtime::ColorMode::Paint && !asset.paint)
    throw cubist::InputError(a.asset + ": has no paint; paint it with cubist-paint (or the editor) to colour it by paint");
  const cubist::vk::MorphSelection morphs = cubist::vk::selectMorphTargets(asset, a.render.morph, a.asset);
  if (a.memory) {
    printMemory(asset, morphs);
    return 0;
  }
  if (a.benchScene) {
    runSceneBench(asset, a);
  } else if (a.bench) {
    runBench(asset, a);
  } else if (a.headless) {
    cubist::runtime::FrameStats stats;
    cubist::runtime::RgbaImage image = cubist::runtime::renderOffscreen(asset, a.render, a.gpu, &stats);
    cubist::runtime::writePng(a.output, image);
    std::cout << a.output << '\n';  // alone: scripts and the golden tests read it (the Regular share is in --stats)
    if (a.stats) stats.writeJson(std::cout);
  } else {
    cubist::runtime::WindowOptions window;
    window.statistics = !a.noOverlay;
    window.frameLimit = a.frames;
    if (!a.screenshot.empty()) window.screenshot = a.screenshot;
    cubist::runtime::runWindow(asset, a.render, a.gpu, window);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("cubist-view: draw a .cubist asset (window, or --headless into a PNG)", "cubist-view");
  Arguments arguments;
  defineOptions(app, arguments);
  app.footer("Window keys: left drag orbit, wheel zoom, W wireframe, C next colouring, H next heat map,\n"
             "B base mesh / ACC, D displacement on/off, K culling on/off, + / - tessellation finer / coarser, 1-4 pick a morph\n"
             "target, [ / ] its weight down / up by 0.1 (every target of the asset is offered; --morph sets the\n"
             "start), S statistics overlay on/off, Esc quit. The title shows the mode, the morph weights and the\n"
             "frame time; the overlay the frame time and rate, the patches drawn and culled, the device's\n"
             "evaluated vertices and triangles, draw calls, device memory, the tessellation and culling.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cubist-view: error: " << e.what() << " (see --help)\n";
    return 1;
  }

  cubist::runtime::ValidationLog log;
  int status = 1;
  try {
    status = run(arguments, log);
  } catch (const std::exception& e) {
    std::cerr << "cubist-view: error: " << e.what() << '\n';
  }
  // Validation output comes after the run (it would otherwise interleave with progress)
  // and turns a clean exit into a failure: a run with --validate passes only when silent.
  if (!log.messages.empty()) {
    std::cerr << "cubist-view: validation reported " << log.messages.size() << " message(s):\n";
    for (const std::string& m : log.messages) std::cerr << "  " << m << '\n';
    if (status == 0) status = 2;
  }
  return status;
}
