#pragma once
// Everything a bake is asked to do, resolved once into typed values (the command line, a test
// or a tool fills it in); validateBakeSettings checks it before any work starts.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cubist/baker/polycube/auto_polycube.h"

namespace cubist {

// A further mesh of the same polycube, baked as a morph target (docs/design/pipeline.md,
// "morph-target blending"): its own polycube map phi_i (same polycube, same levels), and the
// vector displacement B_i = phi_i - p on the FIRST mesh's S_0 and tiles. Named by the file's stem.
struct MorphInput {
  std::filesystem::path meshPath;
  std::optional<std::filesystem::path> strokesPath;
  // The target's per-texel weights, painted as vertex colours over a copy of its mesh
  // (mesh_input.h, loadPaintedSurface).
  std::optional<std::filesystem::path> weightsPath;
};

// What a bake writes: the asset (and report), or only the checked inputs' report, or only the
// automatic polycube.json and strokes.json.
enum class BakeMode { Asset, CheckInputs, PolycubeOnly };

enum class PolycubeAlignment { World, PrincipalAxes };  // the automatic polycube's cell axes

enum class DisplacementKind { Vector, AlongNormal };  // 3-vector offsets, or heights along the ACC normal

// A simplified automatic polycube is kept only where the map carried to it is flip-free and
// within these (the zero-input numbers): fewer corners should never cost the map the
// voxelisation has. Not on the command line; library callers may change it.
struct SimplifiedMapBar {
  double maxAngle = 1.15, maxArea = 1.25;
  double maxHausdorff = 0.006;  // of M's bounding-box diagonal
};

// Without a polycube: how the automatic one is made (auto_polycube.h).
struct AutomaticPolycubeSettings {
  int baseFaces = 500;  // about this many base faces (squares times base_split squared)
  // The corner budget (AutoPolycubeOptions::maxCorners): the base faces come from a coarser
  // polycube split k x k where the finer one has more irregular lattice vertices; 0: k = 1.
  // The default is the benchmark's (docs/design/automatic-polycube.md, Coarse polycubes).
  int maxCorners = 90;
  PolycubeAlignment alignment = PolycubeAlignment::World;
  bool simplify = true;  // cells near half full may change toward fewer corners (voxel_simplify.h)
  // Developer switches (--help-all): ablations, not settings a model should need.
  bool thinPartColumns = true;    // thin parts beside the body get columns of their own
  // Where a mesh with handles gets its control points (auto_polycube.h); cubist-bake tries
  // the other placement where the map from this one folds or its strokes do not match.
  ControlPointPlacement controlPoints = ControlPointPlacement::Outermost;
  double simplifyTolerance = 0.25;  // AutoPolycubeOptions::simplifyTolerance
  SimplifiedMapBar simplifiedMapBar;
  // A coarse polycube from the corner budget is kept only where its map is within these (the
  // map issue's numbers, tighter than the simplification's bar: a coarser layout is worth
  // fewer corners only where the map stays as good as the robust maps are); else the bake at
  // one base face per square is made (bake.cpp, bakeComparingSplits).
  SimplifiedMapBar coarseMapBar{1.10, 1.15, 0.004};
};

// The map's beyond-the-paper steps, each on by default; off only to measure what it does.
struct MapAblations {
  bool relax = true;
  bool capture = true;
  bool chartRepair = true;
  // A hand-made polycube without strokes fitted onto M for its samples (polycube_fit.h).
  bool polycubeFit = true;
};

// Files written beside the asset for a person to look at; they never change the asset.
struct ExtraOutputs {
  std::optional<std::filesystem::path> debugDir;        // M, P, strokes, segmentations, S_n
  std::optional<std::filesystem::path> exportGrid;      // S_n on M as a quad OBJ
  std::optional<std::filesystem::path> exportBase;      // S_0 as a quad OBJ
  std::optional<std::filesystem::path> exportDense;     // reconstructed surface (.obj, .gltf)
  std::optional<std::filesystem::path> exportTextures;  // folder for the full-precision tiles (EXR)
  bool any() const { return debugDir || exportGrid || exportBase || exportDense || exportTextures; }
};

struct BakeSettings {
  std::filesystem::path meshPath;
  std::optional<std::filesystem::path> polycubePath;  // none: an automatic polycube (and strokes)
  std::optional<std::filesystem::path> strokesPath;
  std::vector<MorphInput> morphTargets;  // after the first mesh, in order
  BakeMode mode = BakeMode::Asset;
  std::filesystem::path outputPath;  // may be empty with BakeMode::CheckInputs
  std::optional<std::filesystem::path> reportPath;
  bool fillHoles = false;
  bool largestComponent = false;
  bool repair = false;  // --repair: fix duplicate and degenerate faces, non-manifold edges and vertices, tiny pieces
  double snapToleranceFraction = 0.02;  // of the mesh's bounding-box diagonal
  int levels = 5;                       // S_n: 2^levels grid quads along each base quad's side
  std::optional<int> tileSize;          // every face's tile resolution; none: chosen per face
  double maxError = 0.002;              // the error a face's tile may add, of the diagonal
  DisplacementKind displacement = DisplacementKind::Vector;
  // The heat maps in the asset (chunk HEAT, about as many bytes as the displacement); the
  // report lists the worst places either way.
  bool heatMaps = true;
  AutomaticPolycubeSettings automatic;
  MapAblations ablations;
  ExtraOutputs extras;
  bool showProgress = false;  // one line per stage on stderr
  // Called with each stage's name as it begins, on the bake's thread (the editor's progress);
  // never part of what the asset depends on.
  std::function<void(const std::string& stage)> onStage;
};

inline constexpr int kMaxLevels = 7;
inline constexpr int kMinTileSize = 4;
inline constexpr int kMaxTileSize = 64;

// Throws InputError, naming the flag or file and what to do, for any value the bake would
// refuse later: so a bad setting fails before any work starts.
void validateBakeSettings(const BakeSettings& settings);
// The part of it that looks at the inputs and values only, not at the outputs: enough to
// take a bake's cache record (bake_cache.h) without baking.
void validateBakeInputs(const BakeSettings& settings);

// Where an automatic bake writes its polycube and strokes: beside the asset, named by its stem.
std::filesystem::path automaticPolycubePath(const std::filesystem::path& asset);
std::filesystem::path automaticStrokesPath(const std::filesystem::path& asset);

// A morph target is named by its mesh file's stem.
std::string morphTargetName(const MorphInput& input);

}  // namespace cubist
