#pragma once
// The displacement stage of a bake (paper 4.4 steps 2-3): texels, mips and packing into the
// asset, and the distances of the surface they reconstruct; morph targets on the same tiles.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "cubist/baker/common/stage_timer.h"
#include "cubist/baker/displacement/displacement.h"
#include "cubist/baker/displacement/heat_maps.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

struct DisplacementStageOptions {
  DisplacementOptions bake;
  // The error each face's tile may add, relative to M's bounding-box diagonal: the coarsening
  // of a tile from bake.tileSize (chooseTileSizes) may cost up to it, the quantisation a quarter
  // of it.
  double maxError = 0.002;
  bool coarsenTiles = true;       // else every face keeps bake.tileSize
  bool keepDenseSurface = false;  // for --export-dense, written after the bake
  bool keepFineTiles = false;     // for --export-textures: the full-precision level-0 tiles
  HeatMapOptions heat;            // the asset's heat maps and the report's worst places
  bool writeHeatMaps = true;      // asset.heatMaps (else only the report's summary)
};

struct DisplacementStageResult {
  uint32_t bakedTileSize = 0;  // the fine tiles' resolution, before coarsening
  std::size_t tileSizeCounts[7] = {0, 0, 0, 0, 0, 0, 0};  // faces per log2 tile size
  std::size_t storedTexels = 0;  // all levels of every face, as stored
  std::size_t valuesByWidth[3] = {0, 0, 0};  // quantised values at 4, 8 and 16 bits
  double quantisationStep = 0.0;  // the set's grid, object units
  double quantisationError = 0.0;  // the largest |decoded - float|, relative to M's diagonal
  std::size_t texels = 0, fallbackTexels = 0;
  double fallbackShare = 0.0, texelsPerSecond = 0.0;
  std::size_t denseVertices = 0, denseQuads = 0, denseOpenEdges = 0;
  double hausdorff = 0.0, meshToDense = 0.0, denseToMesh = 0.0;  // relative to M's diagonal
  double rms = 0.0;  // both directions' samples pooled, relative to M's diagonal
  double accLimitMax = 0.0, accLimitRms = 0.0;                   // relative to the limit's diagonal
  std::size_t accLimitSamples = 0;
  std::size_t displacementBytes = 0;  // the tile geometry words and the tile set, as stored
  std::size_t denseMeshBytes = 0;     // float positions + uint32 triangle indices
  std::optional<QuadMesh> denseSurface;  // with DisplacementStageOptions::keepDenseSurface
  std::optional<FaceTiles> fineTiles;    // with DisplacementStageOptions::keepFineTiles
  HeatMapResult heat;                    // also in the asset (chunk HEAT)
};

// Fills asset.displacement and asset.heatMaps from asset.base (the ACC patches are built from its float
// positions, as the runtime builds them), and measures the surface it reconstructs.
DisplacementStageResult runDisplacementStage(Asset& asset, const TriangleMesh& mesh,
                                             const GridSurface& grid, const MapSamples& map,
                                             const DisplacementStageOptions& options,
                                             StageTimer* timer = nullptr);

// Appends the morph target `name` to asset.morphTargets: bakeMapDifference on asset.base's
// S_0 (patches from its float positions, as the runtime builds them) at `bakedTileSize`, on the
// displacement's tiles (their sizes, chains and the same quantisation rule, `maxError`); with
// `painted`, its per-texel weights (bakeWeightTiles) the same way, on a grid of 2^-7. Needs
// vector displacement in `asset`.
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
                                 const GridSurface& grid, const MapSamples& map, uint32_t bakedTileSize,
                                 double maxError, const PaintedWeights* painted = nullptr);

}  // namespace cubist
