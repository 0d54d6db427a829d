#pragma once
// Displacement baking (docs/design/pipeline.md step 8, paper 4.4 steps 2-3): per base face a
// tile of (R+1)^2 corner-sampled texels (displacement_sampling.h) on the ACC surface of the
// fitted S_0, displaced onto the input mesh M; shared edge and corner texels made identical,
// and the tile mip chains built with those texels enforced at every level.
#include <array>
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
  // Vector mode stores phi - p, the map's own correspondence, at every texel: no rays. Ray hits
  // near phi would move each texel along M by up to the trust window below, and that jitter
  // between neighbouring texels (a hit here, phi there) is what makes tiles rough: coarser
  // tiles and narrower values serve the smooth map far better, at the same distance to M
  // (docs/design/displacement.md). Normal mode, which can only store a height, casts them.
  DisplacementMode mode = DisplacementMode::Vector;
  // Normal mode: a ray hit is trusted when it lies within acceptSpacings local texel spacings of phi(u,v)
  // plus acceptOffsetShare of the ACC point's distance from phi; rays reach twice that far.
  // Tight, for a wider window trusts more hits but lets rays land on the wrong sheet of M, and
  // the fallback (phi itself) is never far from M: a higher fallback share costs less distance
  // than wrong hits do. Where the base mesh is coarse for the part (a relaxed map's fingertips)
  // the ACC point is far from phi and a hit half that far off can be on the next finger,
  // leaving part of M bare; hence the offset share of a quarter rather than a half.
  double acceptSpacings = 0.5;
  double acceptOffsetShare = 0.25;
};

struct DisplacementBake {
  FaceTiles displacement;  // level 0, shared texels identical; 3 channels (d) or 1 (h)
  FaceTiles surfaceNormals;  // M's unit normal at each texel's phi, 3 channels (not shared)
  std::size_t texels = 0;          // texels computed (before sharing)
  std::size_t fallbackTexels = 0;  // normal mode: where no trusted ray hit was found, phi used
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

// Every face's tile at its own resolution with its mip chain (displacement_sampling.h, "Edges
// of mixed resolution"), in float: levels[m] of face f holds (r+1)^2 texels, r = size >> m,
// row j, texel i, channel c.
struct TileChain {
  uint32_t size = 0;
  std::vector<std::vector<float>> levels;
};
struct TileChains {
  uint32_t channels = 0;
  std::vector<TileChain> faces;

  const float* at(std::size_t face, uint32_t level, uint32_t i, uint32_t j) const {
    const TileChain& t = faces[face];
    return t.levels[level].data() + (std::size_t(j) * ((t.size >> level) + 1) + i) * channels;
  }
  float* at(std::size_t face, uint32_t level, uint32_t i, uint32_t j) {
    TileChain& t = faces[face];
    return t.levels[level].data() + (std::size_t(j) * ((t.size >> level) + 1) + i) * channels;
  }
};

// Each edge's resolution: the smaller of its two faces' sizes, per face and edge k.
std::vector<std::array<uint32_t, 4>> edgeSizes(const QuadMesh& base, const std::vector<uint32_t>& sizes);

// Fine level-0 tiles (every face at fine.size, shared texels identical) -> every face's chain
// at sizes[f] (each a power of two from 4 to fine.size): level 0 by taking every
// (fine.size / sizes[f])-th texel (corner-sampled grids nest); each edge's chain computed once
// in canonical order at its own resolution (the 1D [1 2 1] / 4 tent per level) and written
// into both faces, interpolated where a face is finer than the edge; inside, each level the
// [1 2 1] x [1 2 1] / 16 tent of the one above; every vertex's texel its level-0 value.
TileChains buildTileChains(const QuadMesh& base, const FaceTiles& fine, const std::vector<uint32_t>& sizes);

// Tile coordinates (i, j) of canonical texel t (0..r) of edge k of a tile of resolution r
// (reversed: bit k of the quad's edge flags, the canonical direction against increasing u / v).
std::pair<uint32_t, uint32_t> canonicalEdgeTexel(int k, bool reversed, uint32_t t, uint32_t r);

// Averages every group of shared texels (below) and writes the average into all of them.
void shareTexels(const QuadMesh& base, FaceTiles& tiles);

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

}  // namespace cubist
