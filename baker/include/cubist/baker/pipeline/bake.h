#pragma once
// The cubist-bake pipeline as a library call: bake() runs the paper's steps on typed values and
// returns what they made; writeBakeOutputs() writes it. cubist-bake is these two calls.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cubist/baker/common/stage_timer.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/pipeline/bake_settings.h"
#include "cubist/baker/pipeline/displacement_stage.h"
#include "cubist/baker/pipeline/map_pipeline.h"
#include "cubist/baker/pipeline/warnings.h"
#include "cubist/baker/base/base_fit.h"
#include "cubist/baker/polycube/auto_polycube.h"
#include "cubist/baker/polycube/polycube_fit.h"
#include "cubist/baker/strokes/tunnel_loops.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/polycube.h"

namespace cubist {

struct MeshStage {
  std::filesystem::path path;
  std::string contentHash;
  LoadedMesh loaded;
};

// The strokes as read (or made), with their tunnel loops appended, snapped onto M and P.
struct StrokeStage {
  std::string name;  // for messages: the file's name, "automatic strokes" or "default strokes"
  std::optional<std::filesystem::path> path;
  enum class Source { File, Automatic, None } source = Source::None;
  std::string contentHash;
  std::size_t sketched = 0;  // strokes in the file, before the tunnel loops
  StrokeFile file;           // as read, tunnel loops appended
  std::vector<TunnelLoopPair> tunnels;
  // Held on the heap: the map's segmentation points at these surfaces, so a result may be moved.
  std::shared_ptr<const SnappedStrokes> snappedStrokes;
  const SnappedStrokes& snapped() const { return *snappedStrokes; }
};

// One simplification of the automatic polycube tried by carrying the map to it.
struct SimplificationTry {
  double tolerance = 0.0;
  MapMetrics metrics;
  std::string missed;  // what of the bar it missed; empty when kept
};

// The polycube the map is made on, and the one it is carried to (a simplification), if any.
struct PolycubeStage {
  bool automatic = false;
  std::filesystem::path path;  // the file read, or where the automatic one is written
  AutoPolycube autoPolycube;   // automatic only
  Polycube mapPolycube;        // what the map is made on
  PolycubeSurface mapSurface;
  std::vector<SimplifiedPolycube> simplifications;  // offered, most changed first
  std::vector<PolycubeSurface> simplifiedSurfaces;
  std::optional<std::size_t> kept;  // into simplifications: the one the map was carried to
  std::vector<SimplificationTry> tried;
  std::string keptJson;  // automatic only: the polycube.json written
  std::string keptHash;
  // The simplification the bake stands by: once the map has decided, the kept one; before
  // (--polycube-only, --check-inputs), the most simplified offered. None: the voxelisation.
  std::optional<std::size_t> shown(bool mapDecided) const {
    if (mapDecided) return kept;
    return simplifications.empty() ? std::nullopt : std::optional<std::size_t>(0);
  }
  const Polycube& keptPolycube() const { return kept ? simplifications[*kept].polycube : mapPolycube; }
  const PolycubeSurface& keptSurface() const { return kept ? simplifiedSurfaces[*kept] : mapSurface; }
};

struct MorphStage {
  MorphInput input;
  std::string name;
  MeshStage mesh;
  StrokeStage strokes;
  std::optional<PaintedSurface> painted;
  std::optional<std::string> weightsHash;
  PolycubeMapOptions mapOptions;
  PolycubeMapResult map;
  MorphTargetReport added;
};

// Where the thin parts' columns were compared against the bake without them: both maps' numbers.
struct ThinPartComparison {
  MapMetrics withColumns, withoutColumns;
};

struct BakeResult {
  BakeMode mode = BakeMode::Asset;
  MeshStage mesh;
  PolycubeStage polycube;
  StrokeStage strokes;
  std::string automaticStrokesJson;  // automatic only: the strokes.json written
  // A hand-made polycube baked without strokes: P fitted onto M, whose lattice vertices' places
  // give the default correspondences (polycube_fit.h).
  std::optional<PolycubeFit> polycubeFit;
  // Written beside the asset where a fitted bake had no strokes file and none is there.
  std::string derivedStrokesJson;
  std::vector<MorphStage> morphs;
  // The stages below are made for BakeMode::Asset only.
  PolycubeMapOptions mapOptions;
  std::optional<PolycubeMapResult> map;
  std::optional<BaseFitResult> base;
  std::optional<DisplacementStageResult> displacement;
  std::optional<Asset> asset;
  std::optional<ThinPartComparison> thinPartColumnsCompared;
  // Zero-input: a coarse polycube split k x k (the corner budget) whose map missed the
  // zero-input bar (or whose bake failed: no numbers), and the bake at one base face per square
  // made to compare; `keptCoarse` says which was kept.
  struct SplitComparison {
    int baseSplit = 1;
    std::optional<MapMetrics> coarse;
    std::string missed;  // what of the bar the coarse map missed, or its bake's error
    MapMetrics fine;
    bool keptCoarse = false;
  };
  std::optional<SplitComparison> splitCompared;
  // A fitted map that folded, and the map from the polycube as it lies, baked to compare.
  struct FitComparison {
    MapMetrics fitted, unfitted;
  };
  std::optional<FitComparison> polycubeFitCompared;
  // Zero-input, genus > 0: where the control points of the kept bake were placed, and the
  // maps of both placements where both were baked (the first folded or failed: no numbers).
  ControlPointPlacement controlPointPlacement = ControlPointPlacement::Outermost;
  std::optional<MapMetrics> outermostControlPointsMap, endMiddleControlPointsMap;
  bool controlPointsCompared = false;
  std::vector<StageRecord> stages;
  double totalSeconds = 0.0;
  std::vector<std::string> warnings;

  nlohmann::json report(const BakeSettings& settings) const;
  // The automatic polycube.json and strokes.json to write beside the asset (automatic only).
  std::vector<std::pair<std::filesystem::path, std::string>> generatedFiles(const BakeSettings& settings) const;
};

// The polycube stage alone, as bake() runs it after loading the mesh: the automatic polycube
// where settings.polycubePath is empty, else the file's (checked against the mesh's genus).
PolycubeStage loadPolycubeStage(const BakeSettings& settings, const MeshStage& mesh, WarningSink& warnings);

// Runs every stage the settings ask for, in memory: nothing is written. Throws InputError for
// bad input (validateBakeSettings first, so bad settings fail before any work).
BakeResult bake(const BakeSettings& settings, WarningSink& warnings);

// Writes the result: the automatic polycube and strokes, the asset and the report (all or
// none), then the extra files the settings ask for.
void writeBakeOutputs(const BakeSettings& settings, const BakeResult& result);

// bake() then writeBakeOutputs(), warnings printed to stderr as they come.
BakeResult runBake(const BakeSettings& settings);

}  // namespace cubist
