// cubist-bake: triangle mesh + polycube (+ strokes) -> .cubist asset (+ report.json). Parses the
// command line into BakeSettings and calls the baker library (pipeline/bake.h).
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "cubist/baker/common/threads.h"
#include "cubist/baker/kitbash/kitbash.h"
#include "cubist/baker/pipeline/bake.h"
#include "cubist/baker/pipeline/bake_cache.h"
#include "cubist/engine/error.h"

namespace {

// A validator whose text stays out of --help (the option's own text says the range).
CLI::Validator quiet(CLI::Validator validator) { return validator.description(""); }

struct CommandLine {
  cubist::BakeSettings settings;
  std::vector<std::string> meshes, strokes, morphWeights;
  std::string report, align = "none", displacement = "vector", polycube, kitbash;
  std::string debugDir, exportGrid, exportBase, exportDense, exportTextures;
  int tile = 0, threads = 0;
  bool checkInputs = false, polycubeOnly = false, noSimplify = false, cacheKey = false;
  bool noRelax = false, noCapture = false, noChartRepair = false, noThinPartColumns = false;
};

void addInputOptions(CLI::App& app, CommandLine& c) {
  CLI::Option* mesh =
      app.add_option("--mesh", c.meshes, "input mesh (.obj .ply .off .stl); more: morph targets named by file stem")
          ->take_all()
          ->type_name("FILE");
  app.add_option("--kitbash", c.kitbash,
                 "a kit-bashing recipe (docs/kitbash-format.md): parts of mapped models glued into NAME.obj, "
                 "NAME.polycube.json and NAME.strokes.json beside the asset, then baked")
      ->type_name("FILE")
      ->excludes(mesh);
  app.add_option("--polycube", c.polycube, "polycube.json; without it one is made and written beside the asset")
      ->type_name("FILE");
  app.add_option("--strokes", c.strokes, "strokes.json drawn on --polycube; one per --mesh, or none")
      ->take_all()
      ->type_name("FILE");
  app.add_option("--morph-weights", c.morphWeights, "per-texel weights of morph target NAME, as vertex colours")
      ->type_name("NAME=FILE");
  app.add_flag("--fill-holes", c.settings.fillHoles, "close the mesh's open boundaries instead of refusing them");
  app.add_flag("--largest-component", c.settings.largestComponent, "keep only the mesh's largest connected component");
  app.add_flag("--repair", c.settings.repair,
               "fix duplicate and degenerate faces, non-manifold edges and vertices, tiny components");
  app.add_option("--snap-tolerance", c.settings.snapToleranceFraction,
                 "how far a stroke point may lie from its surface, of the diagonal (0.02)")
      ->type_name("F")
      ->check(quiet(CLI::PositiveNumber));
}

void addAutomaticOptions(CLI::App& app, CommandLine& c) {
  app.add_option("--base-faces", c.settings.automatic.baseFaces, "without --polycube: about this many base faces (500)")
      ->type_name("N")
      ->check(quiet(CLI::Range(6, 100000)));
  app.add_option("--max-corners", c.settings.automatic.maxCorners,
                 "without --polycube: aim at most this many irregular base vertices by a coarser polycube "
                 "split k x k, kept where its map stays within the numbers (90; 0: one base face per square)")
      ->type_name("N")
      ->check(quiet(CLI::Range(0, 100000)));
  app.add_option("--align", c.align, "without --polycube: cells on the world (none) or principal axes (pca)")
      ->type_name("none|pca")
      ->check(quiet(CLI::IsMember({"pca", "none"})));
  app.add_flag("--no-simplify", c.noSimplify, "without --polycube: keep the voxelised polycube, corners and all");
  app.add_flag("--polycube-only", c.polycubeOnly, "without --polycube: write NAME.polycube.json and NAME.strokes.json, stop");
}

void addOutputOptions(CLI::App& app, CommandLine& c) {
  app.add_option("-o,--output", c.settings.outputPath, "the asset to write (.cubist)")->type_name("FILE");
  app.add_flag("--check-inputs", c.checkInputs, "only load and check the inputs (and write --report)");
  app.add_option("--report", c.report, "where to write report.json")->type_name("FILE");
  app.add_option("--levels", c.settings.levels, "S_n levels: each base face becomes a 2^n x 2^n grid (0-7, 5)")
      ->type_name("N")
      ->check(quiet(CLI::Range(0, cubist::kMaxLevels)));
  app.add_option("--max-error", c.settings.maxError,
                 "error a face's displacement tile may add, of the diagonal; sets tile sizes and precision (0.002)")
      ->type_name("E");
  app.add_option("--displacement", c.displacement, "offsets as 3-vectors, or heights along the ACC normal")
      ->type_name("vector|normal")
      ->check(quiet(CLI::IsMember({"vector", "normal"})));
  app.add_option("--export-base", c.exportBase, "write the base mesh S_0 as a quad OBJ")->type_name("FILE");
  app.add_option("--export-dense", c.exportDense, "write the reconstructed dense surface (.obj, .gltf)")->type_name("FILE");
}

// What an asset build and a look inside a bake need (docs/asset-build.md); listed by --help-all.
void addBuildOptions(CLI::App& app, CommandLine& c, bool shown) {
  const std::string group = shown ? "Build and diagnostics" : "";
  app.add_flag("--cache-key", c.cacheKey,
               "print what the bake's bytes depend on (inputs' hashes, options, version) as JSON; bake nothing")
      ->group(group);
  app.add_option("--threads", c.threads,
                 "at most N threads (default: every core, or OMP_NUM_THREADS); the asset is the same with any")
      ->type_name("N")
      ->check(quiet(CLI::Range(1, 4096)))
      ->group(group);
  app.add_flag("!--no-heat-maps", c.settings.heatMaps,
               "leave the heat maps (cubist-view --color angle|area|distance) out of the asset; report.json still "
               "lists the worst places")
      ->group(group);
  app.add_option("--tile", c.tile, "one tile resolution for every face, 4 to 64 (default: chosen per face)")
      ->type_name("N")
      ->check(quiet(CLI::Range(cubist::kMinTileSize, cubist::kMaxTileSize)) & CLI::Validator(
                                                          [](std::string& v) {
                                                            const int t = std::stoi(v);
                                                            return (t & (t - 1)) == 0
                                                                       ? std::string()
                                                                       : v + " is not a power of two; choose 8, 16, 32, ...";
                                                          },
                                                          ""))
      ->group(group);
  app.add_option("--debug-dir", c.debugDir, "folder for debug files: M, P, strokes, segmentations, S_n")
      ->type_name("DIR")
      ->group(group);
  app.add_option("--export-grid", c.exportGrid, "write S_n mapped onto the mesh as a quad OBJ")
      ->type_name("FILE")
      ->group(group);
  app.add_option("--export-textures", c.exportTextures, "write the displacement and normal arrays as EXR")
      ->type_name("DIR")
      ->group(group);
}

// Ablations a developer needs to measure a step; listed by --help-all only.
void addDeveloperOptions(CLI::App& app, CommandLine& c, bool shown) {
  const std::string group = shown ? "Developer options" : "";
  app.add_flag("--no-relax", c.noRelax, "no relaxation of the map")->group(group);
  app.add_flag("--no-capture", c.noCapture, "no capture of the tips the map passes by")->group(group);
  app.add_flag("--no-chart-repair", c.noChartRepair, "no folds laid out again in charts of the mesh")->group(group);
  app.add_flag("--no-thin-part-columns", c.noThinPartColumns, "without --polycube: no columns for thin parts")
      ->group(group);
  app.add_option("--simplify-tolerance", c.settings.automatic.simplifyTolerance,
                 "without --polycube: how far from half full a cell may change state (0.25)")
      ->type_name("F")
      ->check(quiet(CLI::Range(0.0, 0.5)))
      ->group(group);
}

std::optional<std::filesystem::path> pathOrNone(const std::string& text) {
  return text.empty() ? std::nullopt : std::optional<std::filesystem::path>(text);
}

// The parsed flags as settings; throws InputError for what CLI11 cannot check by itself.
void resolve(CommandLine& c) {
  cubist::BakeSettings& s = c.settings;
  if (c.meshes.empty() && c.kitbash.empty()) throw cubist::InputError("--mesh is required (or --kitbash); see --help");
  if (!c.kitbash.empty() && (!c.polycube.empty() || !c.strokes.empty() || !c.morphWeights.empty() || c.cacheKey))
    throw cubist::InputError("--kitbash takes its meshes, polycubes and strokes from the recipe; leave out --polycube, "
                             "--strokes, --morph-weights and --cache-key");
  if (c.checkInputs && !s.outputPath.empty())
    throw cubist::InputError("--check-inputs writes no asset; leave out -o");
  if (!c.strokes.empty() && c.strokes.size() != c.meshes.size())
    throw cubist::InputError(std::to_string(c.meshes.size()) + " --mesh but " + std::to_string(c.strokes.size()) +
                             " --strokes; give one --strokes per --mesh (in the same order) or none");
  if (!c.meshes.empty()) s.meshPath = c.meshes.front();
  s.polycubePath = pathOrNone(c.polycube);
  if (!c.strokes.empty()) s.strokesPath = c.strokes.front();
  for (std::size_t i = 1; i < c.meshes.size(); ++i)
    s.morphTargets.push_back({c.meshes[i], c.strokes.empty() ? std::nullopt : pathOrNone(c.strokes[i]), std::nullopt});
  for (const std::string& entry : c.morphWeights) {
    const std::size_t equals = entry.find('=');
    const std::string name = entry.substr(0, equals);
    const auto target = std::find_if(s.morphTargets.begin(), s.morphTargets.end(),
                                     [&](const cubist::MorphInput& m) { return cubist::morphTargetName(m) == name; });
    if (equals == std::string::npos || equals == 0 || equals + 1 == entry.size())
      throw cubist::InputError("--morph-weights " + entry + ": give NAME=FILE (NAME a morph target's file stem)");
    if (target == s.morphTargets.end())
      throw cubist::InputError("--morph-weights " + entry + ": no morph target '" + name +
                               (s.morphTargets.empty() ? "'; targets are the meshes after the first --mesh"
                                                       : "'; the targets are the file stems of the meshes after the "
                                                         "first --mesh"));
    if (target->weightsPath)
      throw cubist::InputError("--morph-weights " + entry + ": target '" + name + "' has weights already; give them once");
    target->weightsPath = entry.substr(equals + 1);
  }
  s.mode = c.checkInputs ? cubist::BakeMode::CheckInputs
                         : (c.polycubeOnly ? cubist::BakeMode::PolycubeOnly : cubist::BakeMode::Asset);
  s.reportPath = pathOrNone(c.report);
  if (c.tile != 0) s.tileSize = c.tile;
  s.displacement = c.displacement == "normal" ? cubist::DisplacementKind::AlongNormal : cubist::DisplacementKind::Vector;
  s.automatic.alignment = c.align == "pca" ? cubist::PolycubeAlignment::PrincipalAxes : cubist::PolycubeAlignment::World;
  s.automatic.simplify = !c.noSimplify;
  s.automatic.thinPartColumns = !c.noThinPartColumns;
  s.ablations = {!c.noRelax, !c.noCapture, !c.noChartRepair};
  s.extras = {pathOrNone(c.debugDir), pathOrNone(c.exportGrid), pathOrNone(c.exportBase), pathOrNone(c.exportDense),
              pathOrNone(c.exportTextures)};
  s.showProgress = ::isatty(STDERR_FILENO) != 0;
  if (!c.kitbash.empty()) return;  // runKitbashBake checks each part as its bake would
  if (c.cacheKey) cubist::validateBakeInputs(s);  // writes nothing, so no output is checked
  else cubist::validateBakeSettings(s);
}

}  // namespace

int main(int argc, char** argv) {
  // The map's solvers allocate and free vectors of the grid's size every iteration. Above
  // glibc's mmap threshold each one would come back from the kernel as fresh zeroed pages;
  // kept in the heap, they are reused.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  const bool helpAll = std::any_of(argv + 1, argv + argc, [](const char* a) { return std::strcmp(a, "--help-all") == 0; });
  CLI::App app{"cubist-bake: a dense triangle mesh and a coarse polycube (with optional sketched strokes) -> a Cubist "
               "subdivision asset"};
  CommandLine c;
  addInputOptions(app, c);
  addAutomaticOptions(app, c);
  addOutputOptions(app, c);
  addBuildOptions(app, c, helpAll);
  addDeveloperOptions(app, c, helpAll);
  bool helpAllFlag = false;
  app.add_flag("--help-all", helpAllFlag, "this help with the build, diagnostic and developer options too");
  app.get_formatter()->column_width(34);
  if (helpAll) {
    std::printf("%s", app.help().c_str());
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help
    std::fprintf(stderr, "cubist-bake: error: %s (see --help)\n", error.what());
    return 1;
  }
  try {
    resolve(c);
    if (c.cacheKey) {
      std::printf("%s\n", cubist::bakeCacheRecord(c.settings).dump(2).c_str());
      return 0;
    }
    if (c.threads > 0) cubist::setBakeThreads(c.threads);
    if (!c.kitbash.empty()) cubist::runKitbashBake(c.kitbash, c.settings);
    else cubist::runBake(c.settings);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cubist-bake: error: %s\n", error.what());
    return 1;
  }
  const cubist::BakeSettings& s = c.settings;
  if (s.mode == cubist::BakeMode::CheckInputs) std::printf("cubist-bake: inputs are valid\n");
  else if (s.mode == cubist::BakeMode::PolycubeOnly)
    std::printf("cubist-bake: wrote %s and %s\n", cubist::automaticPolycubePath(s.outputPath).c_str(),
                cubist::automaticStrokesPath(s.outputPath).c_str());
  else std::printf("cubist-bake: wrote %s\n", s.outputPath.c_str());
  return 0;
}
