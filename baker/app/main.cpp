// cubist-bake: triangle mesh + polycube (+ strokes) -> .cubist asset (+ report.json).
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>
#include <exception>

#include "cubist/baker/pipeline/bake.h"
#include "cubist/engine/error.h"

int main(int argc, char** argv) {
  // The map's solvers allocate and free vectors of the grid's size every iteration. Above
  // glibc's mmap threshold each one would come back from the kernel as fresh zeroed pages
  // (a second of page faults on the armadillo); kept in the heap, they are reused.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{"cubist-bake: turns a dense triangle mesh and a coarse polycube (with optional "
               "sketched strokes) into a Cubist subdivision asset"};
  cubist::BakeOptions options;
  std::string report, debugDir;
  std::vector<std::string> meshes, strokes;
  app.add_option("--mesh", meshes,
                 "input triangle mesh (.obj, .ply, .off, .stl); repeat for morph targets: every "
                 "further mesh is baked against the first one's base mesh, named by its file stem")
      ->required()
      ->take_all();
  app.add_option("--polycube", options.polycubePath,
                 "polycube.json; without it the mesh is voxelised into one, written beside the asset "
                 "as NAME.polycube.json (and NAME.strokes.json) for editing");
  app.add_option("--base-faces", options.automaticBaseFaces,
                 "without --polycube: about this many polycube squares (base faces)")
      ->check(CLI::Range(6, 100000));
  std::string align = "none";
  app.add_option("--align", align,
                 "without --polycube: lay the polycube's cells along the mesh's principal axes (pca; "
                 "polycube.json gets a rotation) or the world axes (none)")
      ->check(CLI::IsMember({"pca", "none"}));
  app.add_flag("--no-thin-part-columns", options.automaticKeepGluedParts,
               "without --polycube: leave a thin part that hangs within a cell of the body (a tail along a "
               "rump) in the body's cells, instead of giving it a column of its own and a stroke around it");
  app.add_option("--simplify-tolerance", options.automaticSimplifyTolerance,
                 "without --polycube: cells that M crosses within this of half full may take whichever state "
                 "leaves fewer irregular lattice vertices (default 0.25; if the map carried to it misses the bar, "
                 "half of it, and so on, four tries; 0: keep the voxelisation as it is)")
      ->check(CLI::Range(0.0, 0.5));
  std::vector<double> simplifyBar;
  app.add_option("--simplify-bar", simplifyBar,
                 "ANGLE AREA DISTANCE: keep a simplified polycube only where the map carried to it is flip-free "
                 "and within these (distance: of the diagonal), else a lighter simplification or none (default "
                 "1.15 1.25 0.006, the zero-input numbers)")
      ->expected(3)
      ->check(CLI::PositiveNumber);
  app.add_flag("--polycube-only", options.polycubeOnly,
               "without --polycube: write NAME.polycube.json and NAME.strokes.json beside -o, then stop");
  app.add_option("--strokes", strokes,
                 "strokes.json: sketched stroke correspondences; with several --mesh, one per "
                 "mesh in the same order (or none)")
      ->take_all();
  auto* output = app.add_option("-o,--output", options.outputPath, "the asset to write (.cubist)");
  auto* checkOnly = app.add_flag("--check-inputs", options.checkInputsOnly,
                                 "only load and check the inputs (and write --report); no asset");
  output->excludes(checkOnly);
  app.add_option("--report", report, "where to write report.json");
  app.add_option("--debug-dir", debugDir, "folder for debug files (OBJ of M, P and the strokes)");
  app.add_flag("--fill-holes", options.fillHoles,
               "close open boundaries (minimal-area triangulation, refined and faired)");
  app.add_flag("--largest-component", options.largestComponent,
               "keep only the largest connected component of the mesh");
  app.add_option("--snap-tolerance", options.snapToleranceFraction,
                 "how far a stroke point may lie from the surface, as a fraction of the "
                 "bounding-box diagonal")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--levels", options.levels, "S_n levels: each base quad becomes a 2^n x 2^n grid")
      ->capture_default_str()
      ->check(CLI::Range(0, 7));
  app.add_option("--smoothing-iterations", options.smoothingIterations,
                 "most global smoothing steps (0: none); it stops earlier once distortion stalls")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--smoothing-step", options.smoothingStep, "delta of each global smoothing step")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--relax", options.relax,
               "relax phi toward an isometry P -> M (as-rigid-as-possible, stroke samples held by springs) "
               "before the smoothing: much lower area distortion (beyond the paper); the default where "
               "strokes.json says \"relax\": true, as automatic strokes do");
  app.add_flag("--no-relax", options.noRelax, "no relaxation, even where strokes.json asks for it")
      ->excludes("--relax");
  app.add_flag("--no-capture", options.noCapture,
               "leave the points of M that the smoothed map passes by (spike and claw tips) uncaptured: "
               "no grid vertex is moved onto them before the untangling");
  app.add_flag("--no-chart-repair", options.noChartRepair,
               "leave the folds the untangling leaves as they are: none is laid out again in a chart of the mesh "
               "(Tutte's embedding in a harmonic disc around it)");
  app.add_option("--relax-patch-scale", options.relaxPatchScale,
                 "with --relax: 0 pulls phi toward one isometry of P scaled to M's area; 1 scales each "
                 "patch of P to its patch of M instead (keeps short runs of cubes from pulling off limb tips)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--relax-conformal", options.relaxConformal,
                 "with a relaxation: 0 pulls phi toward an isometry (low area distortion); 1 toward a "
                 "conformal map (low angle distortion, each grid triangle free to scale; can slide off thin "
                 "parts); between, a blend; default: strokes.json's \"relax_conformal\", else 0")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--relax-coverage", options.relaxCoverage,
                 "with a relaxation: stiffness of the springs by which mesh vertices the grid has left "
                 "(more than half a grid edge away) pull it back, so that it stays on thin parts; 0: none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--relax-injective", options.relaxInjective,
               "with a relaxation: hold every unfolded grid triangle to a barrier energy (symmetric "
               "Dirichlet, or its blend with the angle distortion under --relax-conformal), shorten each "
               "step until none folds, and carry the map onto the relaxation's finer level through the "
               "patch maps; the default where strokes.json says \"relax_injective\": true");
  app.add_option("--stretch", options.stretchIterations,
                 "stretch-minimising reweightings of the patch maps' discs (beyond the paper): limb ends "
                 "the harmonic maps compress get more of the grid (lower area distortion and Hausdorff "
                 "distance, higher angle distortion); 0 keeps the mean-value maps; default: strokes.json's "
                 "\"stretch\", else 0")
      ->check(CLI::Range(0, 20));
  app.add_flag("--lattice-samples", options.latticeSamples,
               "also pair the polycube's lattice vertices with their nearest mesh points as samples "
               "(where they agree with the strokes); always on without --strokes; the default where strokes.json "
               "says \"lattice_samples\": true");
  std::vector<std::string> morphWeights;
  app.add_option("--morph-weights", morphWeights,
                 "NAME=FILE: per-texel weights for morph target NAME (a further --mesh's file stem), "
                 "painted as vertex colours (white 1, black 0) on a copy of that mesh (.ply, .off, .obj); "
                 "the viewer's weight for NAME then scales them");
  std::string exportGrid, exportBase;
  app.add_option("--export-grid", exportGrid, "write S_n mapped onto the mesh as a quad OBJ");
  app.add_option("--export-base", exportBase, "write the base mesh S_0 as a quad OBJ");
  std::string exportDense, exportTextures, displacementMode = "vector";
  app.add_option("--tile", options.tileSize,
                 "displacement tile resolution per base face (a power of two; default 2^levels)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--displacement", displacementMode,
                 "vector (RGB16F, default) or normal (scalar along the ACC normal, R16F)")
      ->check(CLI::IsMember({"vector", "normal"}));
  app.add_option("--export-dense", exportDense,
                 "write the reconstructed dense surface as one welded mesh (.obj or .gltf)");
  app.add_option("--export-textures", exportTextures,
                 "write the displacement and normal arrays as EXR into this folder");
  CLI11_PARSE(app, argc, argv);
  options.displacementAlongNormal = displacementMode == "normal";
  options.automaticAlignPca = align == "pca";
  if (!simplifyBar.empty()) options.simplifiedMapBar = {simplifyBar[0], simplifyBar[1], simplifyBar[2]};
  if (!exportDense.empty()) options.exportDense = exportDense;
  if (!exportTextures.empty()) options.exportTextures = exportTextures;
  if (options.outputPath.empty() && !options.checkInputsOnly) {
    std::fprintf(stderr, "cubist-bake: error: -o is required (or --check-inputs); see --help\n");
    return 1;
  }
  if (!exportGrid.empty()) options.exportGrid = exportGrid;
  if (!exportBase.empty()) options.exportBase = exportBase;

  if (!strokes.empty() && strokes.size() != meshes.size()) {
    std::fprintf(stderr,
                 "cubist-bake: error: %zu --mesh but %zu --strokes; give one --strokes per --mesh "
                 "(in the same order) or none\n",
                 meshes.size(), strokes.size());
    return 1;
  }
  options.meshPath = meshes.front();
  if (!strokes.empty()) options.strokesPath = strokes.front();
  for (std::size_t i = 1; i < meshes.size(); ++i) {
    cubist::MorphInput input{meshes[i], std::nullopt, std::nullopt};
    if (!strokes.empty()) input.strokesPath = strokes[i];
    options.morphTargets.push_back(input);
  }
  for (const std::string& entry : morphWeights) {
    const std::size_t equals = entry.find('=');
    const std::string name = entry.substr(0, equals);
    const auto target = std::find_if(options.morphTargets.begin(), options.morphTargets.end(),
                                     [&](const cubist::MorphInput& m) { return m.meshPath.stem().string() == name; });
    std::string error;
    if (equals == std::string::npos || equals == 0 || equals + 1 == entry.size())
      error = "--morph-weights " + entry + ": give NAME=FILE (NAME a morph target's file stem)";
    else if (target == options.morphTargets.end())
      error = "--morph-weights " + entry + ": no morph target '" + name + "'" +
              (options.morphTargets.empty() ? std::string("; targets are the meshes after the first --mesh")
                                            : "; the targets are the file stems of the meshes after the first --mesh");
    else if (target->weightsPath)
      error = "--morph-weights " + entry + ": target '" + name + "' has weights already; give them once";
    if (!error.empty()) {
      std::fprintf(stderr, "cubist-bake: error: %s\n", error.c_str());
      return 1;
    }
    target->weightsPath = entry.substr(equals + 1);
  }
  if (!report.empty()) options.reportPath = report;
  if (!debugDir.empty()) options.debugDir = debugDir;
  options.showProgress = ::isatty(STDERR_FILENO) != 0;

  try {
    cubist::runBake(options);
  } catch (const cubist::InputError& error) {
    std::fprintf(stderr, "cubist-bake: error: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cubist-bake: error: %s\n", error.what());
    return 1;
  }
  if (options.checkInputsOnly) std::printf("cubist-bake: inputs are valid\n");
  else if (options.polycubeOnly)
    std::printf("cubist-bake: wrote %s and %s\n", cubist::automaticPolycubePath(options.outputPath).c_str(),
                cubist::automaticStrokesPath(options.outputPath).c_str());
  else std::printf("cubist-bake: wrote %s\n", options.outputPath.c_str());
  return 0;
}
