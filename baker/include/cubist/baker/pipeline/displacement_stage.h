#pragma once
// The displacement stage of a bake (paper 4.4 steps 2-3): texels, mips and packing into the
// asset, and the distances of the surface they reconstruct; morph targets on the same tiles.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "cubist/baker/common/stage_timer.h"
#include "cubist/baker/displacement/displacement.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

struct DisplacementStageOptions {
  DisplacementOptions bake;
  bool keepDenseSurface = false;  // for --export-dense, written after the bake
};

struct DisplacementStageResult {
  uint32_t tileSize = 0, tileLevels = 0, layerSize = 0, layers = 0, textureLevels = 0;
  std::size_t texels = 0, fallbackTexels = 0;
  double fallbackShare = 0.0, texelsPerSecond = 0.0;
  std::size_t denseVertices = 0, denseQuads = 0, denseOpenEdges = 0;
  double hausdorff = 0.0, meshToDense = 0.0, denseToMesh = 0.0;  // relative to M's diagonal
  double accLimitMax = 0.0, accLimitRms = 0.0;                   // relative to the limit's diagonal
  std::size_t accLimitSamples = 0;
  std::size_t displacementBytes = 0;  // both arrays, all levels, as stored
  std::size_t denseMeshBytes = 0;     // float positions + uint32 triangle indices
  std::optional<QuadMesh> denseSurface;  // with DisplacementStageOptions::keepDenseSurface
};

// Fills asset.displacement from asset.base (the ACC patches are built from its float
// positions, as the runtime builds them), and measures the surface it reconstructs.
DisplacementStageResult runDisplacementStage(Asset& asset, const TriangleMesh& mesh,
                                             const GridSurface& grid, const MapSamples& map,
                                             const DisplacementStageOptions& options,
                                             StageTimer* timer = nullptr);

// Appends the morph target `name` to asset.morphTargets: bakeMapDifference on asset.base's
// S_0 (patches from its float positions, as the runtime builds them) at the displacement's
// tile size, the same mips as the displacement (buildTileMips) and the same packing, so the
// array has the displacement array's layout; with `painted`, its per-texel weights
// (bakeWeightTiles) the same way. Needs vector displacement in `asset`.
struct PaintedSurface;
// Painted per-texel weights with the query over their surface (built once by the caller).
struct PaintedWeights {
  const PaintedSurface& surface;
  const SurfaceQuery& query;
};
struct MorphTargetReport {
  double largestOffset = 0.0;     // the largest |B|, object units
  double weightsDistance = 0.0;   // with painted weights: the farthest texel from them, relative to M's diagonal
  double meanWeight = 0.0;        // with painted weights: over the level-0 texels
};
MorphTargetReport addMorphTarget(Asset& asset, const std::string& name, const TriangleMesh& mesh,
                                 const GridSurface& grid, const MapSamples& map,
                                 const PaintedWeights* painted = nullptr);

}  // namespace cubist
