#pragma once
// Displacement baking (DESIGN.md step 8, paper 4.4 steps 2-3): per base face a tile of
// (R+1)^2 corner-sampled texels (displacement_sampling.h) on the ACC surface of the fitted
// S_0, displaced onto the input mesh M; shared edge and corner texels made identical, and
// the tile mip chains built with those texels enforced at every level.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/acc_patches.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

// Per-face tiles at one level, in float: texel (i, j) of face f (i along u, j along v) at
// data[((f * (size + 1) + j) * (size + 1) + i) * channels].
struct FaceTiles {
  uint32_t size = 0;  // R_m, quads per tile side
  uint32_t channels = 0;
  std::vector<float> data;

  std::size_t index(std::size_t face, uint32_t i, uint32_t j) const {
    return ((face * (size + 1) + j) * (size + 1) + i) * channels;
  }
  float* at(std::size_t face, uint32_t i, uint32_t j) { return data.data() + index(face, i, j); }
  const float* at(std::size_t face, uint32_t i, uint32_t j) const {
    return data.data() + index(face, i, j);
  }
};

struct DisplacementOptions {
  uint32_t tileSize = 0;  // R, a power of two; 0: the grid's resolution 2^levels
  DisplacementMode mode = DisplacementMode::Vector;
  // A ray hit is trusted when it lies within acceptSpacings local texel spacings of phi(u,v)
  // plus acceptOffsetShare of the ACC point's distance from phi; rays reach twice that far.
  // (bunny-small, tile 32: 2 spacings gave 11% fallback but Hausdorff 0.0068; 0.5 gives 51%
  // and 0.0048, against S_n's 0.0045.) Where the base mesh is coarse for the part (a relaxed
  // map's fingertips) the ACC point is far from phi and a hit half that far off can be on the
  // next finger, leaving part of M bare: the relaxed armadillo's dense surface 0.0072 against
  // S_n's 0.0048 at a share of 0.5, 0.0048 at 0.25 (fallback 23% -> 46%); at 0.25 bunny-small
  // 0.0048 -> 0.0045, spot 0.0053 -> 0.0024, 3holes 0.0021 -> 0.0014.
  double acceptSpacings = 0.5;
  double acceptOffsetShare = 0.25;
};

struct DisplacementBake {
  FaceTiles displacement;  // level 0, shared texels identical; 3 channels (d) or 1 (h)
  FaceTiles normals;       // level 0, unit mesh normals, 3 channels
  std::size_t texels = 0;          // texels computed (before sharing)
  std::size_t fallbackTexels = 0;  // where no trusted ray hit was found: phi(u,v) - p used
  double seconds = 0.0;            // of the texel loop alone
};

// base: the fitted S_0 (the asset's base mesh, in double); patches: buildAccPatches(base)
// from the float positions the asset stores; grid/map: S_n and phi on it (the grid's base
// faces are base's quads); mesh/meshQuery: M. Shared texels are averaged and written back
// bit for bit into every face that has them.
DisplacementBake bakeDisplacement(const QuadMesh& base, const AccPatches& patches,
                                  const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                  const GridSurface& grid, const MapSamples& map,
                                  const DisplacementOptions& options);

// A morph target's level-0 tiles (3 channels) on the same S_0 and tiles as the base
// displacement: B(u, v) = phi(u, v) - p(u, v) at every texel, phi the target mesh's map
// (grid/map: the same polycube and levels as the base mesh's, so the same grid domain) and
// p the ACC point of `patches`. No rays: the map is the target's correspondence, which a
// blend between displacements needs at every texel. Shared texels are averaged as in
// bakeDisplacement.
FaceTiles bakeMapDifference(const QuadMesh& base, const AccPatches& patches,
                            const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                            const GridSurface& grid, const MapSamples& map, uint32_t tileSize);

// A morph target's per-texel weights (asset.h), level 0, 1 channel: at every texel the
// painted weight at the point of `painted` closest to phi(u, v) (barycentric between its
// vertices' weights, clamped to [0, 1]), phi the target mesh's map as in bakeMapDifference.
// Shared texels are averaged. `farthest` gets the largest distance from phi(u, v) to the
// painted surface (how well it covers the target mesh).
FaceTiles bakeWeightTiles(const QuadMesh& base, const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                          const GridSurface& grid, const MapSamples& map, const TriangleMesh& painted,
                          const std::vector<float>& paintedWeights, const SurfaceQuery& paintedQuery,
                          uint32_t tileSize, double& farthest);

// Tile level 0 (shared texels already identical) -> levels 0..log2(R): tent filter, then
// every edge's texels recomputed once in canonical order and every vertex's texel set to
// its level-0 value, in all faces. `normalise`: renormalise the 3-vectors (normal maps).
std::vector<FaceTiles> buildTileMips(const QuadMesh& base, const FaceTiles& level0, bool normalise);

// Averages every group of shared texels (below) and writes the average into all of them.
void shareTexels(const QuadMesh& base, FaceTiles& tiles, bool normalise);

// The faces and tile positions that hold one shared texel: used by the bake and by tests.
struct SharedTexel {
  uint32_t face;
  uint32_t i;
  uint32_t j;
};
// For a tile resolution r: every group of texels (>= 2) that must hold the same value; each
// group lists its texels in face order. Corner groups come first (one per vertex), then the
// inner texels of each edge in canonical order.
std::vector<std::vector<SharedTexel>> sharedTexelGroups(const QuadMesh& base, uint32_t r);

}  // namespace cubist

// ---- The bake stage: everything above, plus packing, metrics and exports ----
namespace cubist {

class StageTimer;

struct DisplacementStageOptions {
  DisplacementOptions bake;
  std::optional<std::filesystem::path> exportDense;     // .obj or .gltf
  std::optional<std::filesystem::path> exportTextures;  // folder for the EXR arrays
};

struct DisplacementStageReport {
  uint32_t tileSize = 0, tileLevels = 0, layerSize = 0, layers = 0, textureLevels = 0;
  std::size_t texels = 0, fallbackTexels = 0;
  double fallbackShare = 0.0, texelsPerSecond = 0.0;
  std::size_t denseVertices = 0, denseQuads = 0, denseOpenEdges = 0;
  double hausdorff = 0.0, meshToDense = 0.0, denseToMesh = 0.0;  // relative to M's diagonal
  double accLimitMax = 0.0, accLimitRms = 0.0;                   // relative to the limit's diagonal
  std::size_t accLimitSamples = 0;
  std::size_t displacementBytes = 0;  // both arrays, all levels, as stored
  std::size_t denseMeshBytes = 0;     // float positions + uint32 triangle indices
};

// Fills asset.displacement from asset.base (the ACC patches are built from its float
// positions, as the runtime builds them), writes the exports, and measures.
DisplacementStageReport runDisplacementStage(Asset& asset, const TriangleMesh& mesh,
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
