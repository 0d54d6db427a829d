#pragma once
// Steps 3-6 of the bake as one call: segmentation, patch maps, global smoothing, metrics.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/patch_maps.h"
#include "cubist/baker/map/smoothing.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/map/repair/capture.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/baker/map/repair/relaxation.h"
#include "cubist/baker/map/repair/chart_repair.h"
#include "cubist/baker/map/repair/surface_untangle.h"
#include "cubist/baker/segmentation/segmentation.h"
#include "cubist/baker/common/stage_timer.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {

// A point of P and the point of M it is paired with.
struct FittedSample {
  glm::dvec3 polycube{0.0}, mesh{0.0};
};

struct PolycubeMapOptions {
  int levels = 5;  // S_n: each base quad becomes a 2^n x 2^n grid
  SegmentationOptions segmentation;
  // The patch maps' discs (disc_map.h). stretchIterations > 0 (beyond the paper, off by
  // default): fewer compressed limb ends, for more angle distortion; README has measurements.
  DiscMapOptions discs;
  SmoothingOptions smoothing;
  bool smooth = true;
  // Points of M the image passes by (spike and claw tips) captured by grid vertices, which the
  // untangling then holds (beyond the paper; polycube_map.h).
  CaptureOptions capturing;
  bool capture = true;
  // Local untangling of folds the smoothing left (beyond the paper; polycube_map.h).
  UntangleOptions untangling;
  bool untangle = true;
  // With the untangling: the folds it leaves laid out again in charts of M (polycube_map.h).
  ChartRepairOptions chartRepair;
  bool repairInCharts = true;
  // Relaxation (beyond the paper: ARAP, or with RelaxationOptions::injective a barrier) after the
  // patch maps, stroke samples held by springs.
  RelaxationOptions relaxation;
  bool relax = false;
  // A map carried to another polycube (carryPolycubeMap) is smoothed, before its untangling,
  // only at its filled vertices and this many rings around them: the filling compresses M's
  // part under a flattened step, and smoothing the whole map costs seconds for no better map
  // (docs/design/map-carrying.md).
  int carrySmoothingRings = 16;
  int carrySmoothingSteps = 100;
  // Pair P's lattice vertices with their nearest mesh points as extra samples (where they
  // agree with the strokes). Without strokes they are the only correspondences and always
  // used; with strokes they are off by default: on coarse meshes the many small patches they
  // make measured worse (bunny-small, level 5: area distortion 11.7 against 1.76 without).
  bool latticeSamples = false;
  // Pair each lattice vertex with M where a ray along the vertex's normal meets it (front
  // facing, at most twice the closest point's distance) instead of with the closest point.
  // For automatic polycubes, which lie within a cell of M: there the closest point jumps
  // across thin parts and narrow holes (spot from the mesh alone: 153 flips -> 0). On hand-made
  // polycubes, far from M's shape, the closest point is better (a square ring on a round
  // torus: angle 1.15 against 1.28). Set from strokes.json's "lattice_pairing".
  bool latticeAlongNormals = false;
  // For a hand-made polycube baked without strokes: points of P paired with where P's fit onto
  // M puts them (polycube_fit.h), the samples in place of the lattice vertices. Empty: none.
  std::vector<FittedSample> fittedSamples;
};

struct PolycubeMapResult {
  Segmentation segmentation;  // refers to the SnappedStrokes' surfaces
  GridSurface grid;
  MapSamples map;
  PatchMapStats patchMaps;
  SmoothingResult smoothing;
  CaptureResult capture;
  UntangleResult untangle;
  SurfaceUntangleResult untangleOnSurface;
  ChartRepairResult chartRepair;
  RelaxationResult relaxation;
  MapMetrics metrics;
  // Carried from another polycube (carryPolycubeMap): grid vertices whose image was carried,
  // and those filled.
  std::size_t carriedVertices = 0, filledVertices = 0;
  bool defaultCorrespondences = false;  // no strokes: samples at the polycube's lattice vertices
  std::size_t samples = 0;
};

// Strokes that do not cut M and P alike: the message, and the two segmentations for a person
// to look at (export/debug_output.h).
class SegmentationMismatch : public InputError {
public:
  SegmentationMismatch(const std::string& message, Segmentation segments)
      : InputError(message), segmentation(std::move(segments)) {}
  Segmentation segmentation;
};

// `snapped` holds M and the refined P with the strokes on them (possibly none). Throws
// SegmentationMismatch when the strokes do not cut M and P alike.
// `timer`, when given, records the sub-stages.
PolycubeMapResult buildPolycubeMap(const SnappedStrokes& snapped, const Polycube& polycube,
                                   const PolycubeSurface& surface, const PolycubeMapOptions& options,
                                   const std::string& strokesName, StageTimer* timer = nullptr);

// A map made on `from` (buildPolycubeMap's result, `snapped` on from's surface) carried to `to`,
// on the same lattice (map_carry.h), then captured, untangled and measured on to's grid as
// buildPolycubeMap does. Everything else in the result is `made`'s.
PolycubeMapResult carryPolycubeMap(const PolycubeMapResult& made, const SnappedStrokes& snapped, const Polycube& from,
                                   const Polycube& to, const PolycubeSurface& toSurface,
                                   const PolycubeMapOptions& options, StageTimer* timer = nullptr);

// The map's first stage alone: M and P cut by the strokes (and the lattice samples where the
// options ask for them, or where there are no sketched strokes). Its `inconsistency` says
// where the two segmentations differ; throws InputError for strokes that cannot be drawn.
Segmentation segmentForMap(const SnappedStrokes& snapped, const PolycubeSurface& surface,
                           const PolycubeMapOptions& options);

// Default correspondences for a bake without strokes: each vertex of P's base surface paired
// with the mesh vertex nearest to it, or nearest to where its normal meets M
// (PolycubeMapOptions::latticeAlongNormals).
std::vector<PointSample> latticeVertexSamples(const PolycubeSurface& surface, const TriangleMesh& refinedPolycube,
                                              const TriangleMesh& mesh, bool alongNormals = false);

// Each fitted sample's points snapped to the nearest vertices of the refined P and of M.
std::vector<PointSample> fittedPointSamples(const std::vector<FittedSample>& fitted, const TriangleMesh& refinedPolycube,
                                            const TriangleMesh& mesh);

}  // namespace cubist
