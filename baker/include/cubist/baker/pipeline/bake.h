#pragma once
// The cubist-bake pipeline as a library call, so tests and tools can drive it directly.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cubist {

// A further mesh of the same polycube, baked as a morph target (DESIGN.md, "morph-target
// blending"): its own polycube map phi_i (same polycube, same levels), and the vector
// displacement B_i = phi_i - p on the FIRST mesh's S_0 and tiles. Named by the file's stem.
struct MorphInput {
  std::filesystem::path meshPath;
  std::optional<std::filesystem::path> strokesPath;
  // The target's per-texel weights (asset.h), painted as vertex colours over a copy of its
  // mesh (--morph-weights NAME=FILE; mesh_input.h, loadPaintedSurface).
  std::optional<std::filesystem::path> weightsPath;
};

struct BakeOptions {
  std::filesystem::path meshPath;
  std::filesystem::path polycubePath;  // empty: an automatic polycube (and strokes)
  int automaticBaseFaces = 500;        // the automatic polycube's target square count
  bool automaticAlignPca = false;      // the automatic polycube on M's principal axes (--align pca)
  bool automaticKeepGluedParts = false;  // no columns for thin parts beside the body (--no-thin-part-columns)
  double automaticSimplifyTolerance = 0.25;  // --simplify-tolerance (AutoPolycubeOptions::simplifyTolerance)
  // A simplified automatic polycube is kept only where the map carried to it meets these (the
  // zero-input numbers: flip-free and within them); the first simplification offered that does
  // is kept, and where none does the unsimplified polycube and its map.
  struct SimplifiedMapBar {
    double maxAngle = 1.15, maxArea = 1.25;
    double maxHausdorff = 0.006;  // of M's bounding-box diagonal
  } simplifiedMapBar;
  bool polycubeOnly = false;           // write the automatic polycube.json and strokes.json, then stop
  std::optional<std::filesystem::path> strokesPath;
  std::filesystem::path outputPath;  // may be empty with checkInputsOnly
  std::optional<std::filesystem::path> reportPath;
  std::optional<std::filesystem::path> debugDir;
  bool fillHoles = false;
  bool largestComponent = false;
  double snapToleranceFraction = 0.02;
  int levels = 5;                 // S_n resolution: 2^levels grid quads per base quad side
  int smoothingIterations = 300;  // 0 turns global smoothing off
  double smoothingStep = 0.05;    // delta of each explicit smoothing step
  bool relax = false;             // relaxation of phi (ARAP, or the barrier) before the smoothing, whatever strokes.json says
  bool noRelax = false;           // none, whatever strokes.json says
  double relaxPatchScale = 0.0;   // RelaxationOptions::patchScaleBlend
  double relaxCoverage = 10.0;    // RelaxationOptions::coverageStiffness
  bool relaxInjective = false;    // RelaxationOptions::injective, or strokes.json's
  std::optional<double> relaxConformal;  // RelaxationOptions::conformalBlend, over strokes.json's
  std::optional<int> stretchIterations;  // DiscMapOptions::stretchIterations (--stretch); else strokes.json's, else 0
  bool noCapture = false;         // PolycubeMapOptions::capture off
  bool noChartRepair = false;     // PolycubeMapOptions::repairInCharts off
  bool latticeSamples = false;    // add the polycube's lattice vertices as samples beside strokes
  std::optional<std::filesystem::path> exportGrid;  // S_n on M as a quad OBJ
  std::optional<std::filesystem::path> exportBase;  // S_0 as a quad OBJ
  int tileSize = 0;                     // displacement tile resolution; 0: 2^levels
  bool displacementAlongNormal = false;  // scalar (R16F) displacement instead of vector
  std::optional<std::filesystem::path> exportDense;     // reconstructed surface (.obj, .gltf)
  std::optional<std::filesystem::path> exportTextures;  // folder for the EXR texture arrays
  bool checkInputsOnly = false;  // load and validate M, P and S, write the report, no asset
  std::vector<MorphInput> morphTargets;  // after the first mesh, in order
  bool showProgress = false;  // one line per stage on stderr (only when it is a terminal)
};

// Where an automatic bake writes its polycube and strokes: beside the asset, named by its stem.
std::filesystem::path automaticPolycubePath(const std::filesystem::path& asset);
std::filesystem::path automaticStrokesPath(const std::filesystem::path& asset);

// Runs every stage that exists, then writes the asset (and the report) atomically.
// Throws InputError for bad input; on any error nothing is left at the output paths.
void runBake(const BakeOptions& options);

}  // namespace cubist
