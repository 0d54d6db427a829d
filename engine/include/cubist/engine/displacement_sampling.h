#ifndef CUBIST_ENGINE_DISPLACEMENT_SAMPLING_H
#define CUBIST_ENGINE_DISPLACEMENT_SAMPLING_H
// The one source of truth for addressing and sampling the per-face displacement (and normal)
// tiles of an asset. Like patch_eval.h it compiles as C++ (engine's CPU reconstruction,
// sampleDisplacement at the end of this file) and as GLSL (a shader does `#define CUBIST_GLSL 1`
// and includes it with GL_GOOGLE_include_directive), so the CPU and the GPU compute the
// same texel coordinates, weights and sums in the same order.
//
// Tiles. Every base face f has a tile of (R+1) x (R+1) texels at mip level 0, R = 2^k the
// tile resolution (`size`, the same for every face of an asset). Texel-CORNER sampling:
// texel (i, j) of a level-m tile (resolution R_m = R >> m) holds the value at
// (u, v) = (i / R_m, j / R_m), i, j = 0..R_m; i runs along u (corner 0 -> 1), j along v
// (corner 0 -> 3), with the face's (u,v) convention of patch_eval.h. So the texels of the
// boundary row/column lie exactly on the face's edges and corners: those texels are the
// shared ones, stored bit-identically in every face that has the edge or corner.
// A tile has cubistTileLevelCount(R) levels: R_m = R, R/2, ... down to
// kCubistTileMinResolution (5 x 5 texels), or just level 0 when R is smaller. Coarser levels
// would cost more than they give: the corner texels' "+1" does not shrink with the level, so
// 2 x 2 tiles would pack at a quarter of level 0's density and set the layer size.
//
// Packing. Tiles sit in the layers of a 2D texture array of square layers, `layerSize`
// texels wide at level 0 (a power of two, at most 4096), with a full mip chain
// (log2(layerSize) + 1 levels; levels below the tiles' last one hold plain 2x2 averages and
// are never addressed). A face's tile is slot `slot` of layer `layer`. At tile level m the
// slots of a layer form a grid of square cells, `pitch(m) = R_m + 1 + 2 * gutter` texels
// apart, `columns(m) = (layerSize >> m) / pitch(m)` per row, filled row by row; the tile's
// texel (i, j) is at texel (x0 + i, y0 + j) of mip level m of the layer, with
// x0 = (slot % columns(m)) * pitch(m) + gutter, y0 = (slot / columns(m)) * pitch(m) + gutter.
// (A per-level grid and not shifted level-0 offsets, because the corner texel's "+1" does not
// halve with the level.) The gutter is 0 texels: sampling is by texelFetch of four texels and
// the bilinear blend below, and every tap lies inside the tile's own (R_m+1)^2 texels, so no
// texel of another tile (or undefined texel) is ever read. Do not sample tiles with hardware
// filtering (sampler2DArray with LINEAR or mip interpolation).
//
// Texel data: displacement RGB16F (vector mode: d, so that the surface is p + d) or R16F
// (normal mode: h, so that the surface is p + h * n), normals RGB16F (unit, object space, of
// the input mesh). The runtime may upload RGB as RGBA16F.
//
// Mip level m of a tile: texel (i, j) of level m+1 is the [1 2 1] x [1 2 1] / 16 tent filter
// of level m around texel (2i, 2j). Then the shared texels are enforced: each edge's texels
// are the 1D [1 2 1] / 4 tent of the level-m edge texels, computed once per edge in its
// canonical direction (lower vertex id -> higher) and written to both faces; each vertex's
// texel keeps its single level-0 value at every level (at irregular vertices, valence != 4,
// this explicit value is the only one any face uses). So every level has bit-identical
// shared edge and corner texels.
//
// Watertightness. A point on edge k of a face (u or v exactly 0 or 1; edges as in
// patch_eval.h) is sampled by a 1D interpolation of that edge's texels read in the edge's
// canonical direction: the canonical parameter is s = w or 1 - w by bit k of edgeFlags (the
// same bits as AccPatch::edgeFlags). Two faces that give complementary parameters w and
// 1 - w (exact for any k / 2^m) therefore fetch the same two texel values (shared texels are
// identical), with the same weight, and blend them with the same float expression: the same
// displacement bit for bit. Vector mode adds it to the ACC position, which patch_eval.h makes
// bit-identical on shared edges, so p + d matches exactly: no cracks. A caller whose two
// parameters are not exactly complementary computes the canonical s itself and calls
// cubistDisplacementEdgeTaps. The level at a point of an edge must depend on that edge only
// (e.g. cubistDisplacementLevelForTessLevel of the edge's outer tessellation level), so both
// faces read the same level. In normal mode the ACC normal n is not shared bit for bit across
// an edge (ACC-2 normals are only approximately continuous), so p + h * n can open cracks of
// size |h| * |n_f - n_g|: use vector mode (the default) where exact closure matters.

#ifdef CUBIST_GLSL
#define CUBIST_DS_FN
#define CUBIST_DS_IN(T) in T
#define CUBIST_DS_OUT(T) out T
#define CUBIST_DS_PRECISE precise
#else
#include <cmath>
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#define CUBIST_DS_FN inline
#define CUBIST_DS_IN(T) const T&
#define CUBIST_DS_OUT(T) T&
#define CUBIST_DS_PRECISE

namespace cubist::displacement_sampling {
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uint = std::uint32_t;
using std::floor;
#endif

const uint kCubistDisplacementVector = 0u;  // RGB16F d: p + d
const uint kCubistDisplacementNormal = 1u;  // R16F h: p + h * n
const uint kCubistTileGutter = 0u;

// A face's tile record: eight 32-bit words, so an array of them is a std430 buffer
// (asset chunk DTIL holds exactly these words, in this order).
struct CubistTile {
  uint layer;      // texture-array layer
  uint slot;       // slot within the layer (see "Packing")
  uint size;       // R: tile resolution in quads at level 0, a power of two
  uint levels;     // tile mip levels: cubistTileLevelCount(size)
  uint edgeFlags;  // bit k: edge k runs from the higher to the lower vertex id (AccPatch)
  uint layerSize;  // layer width and height at texture level 0
  uint offsetX;    // texel of the tile's (0,0) at level 0 (= the level-0 origin, redundant)
  uint offsetY;
};

// The four texels to fetch (mip level `level`, layer tile.layer) and the blend weights:
// value = cubistBlendTaps(t00, t10, t01, t11, taps) where t00 is the texel at (x0, y0),
// t10 at (x1, y0), t01 at (x0, y1), t11 at (x1, y1).
struct CubistTaps {
  uint level;
  uint x0;
  uint y0;
  uint x1;
  uint y1;
  float fx;  // weight of the x1 column
  float fy;  // weight of the y1 row
};

const uint kCubistTileMinResolution = 4u;

CUBIST_DS_FN uint cubistTileResolution(uint size, uint level) { return size >> level; }

CUBIST_DS_FN uint cubistTileLevelCount(uint size) {
  uint levels = 1u;
  while ((size >> levels) >= kCubistTileMinResolution) levels += 1u;
  return levels;
}

CUBIST_DS_FN uint cubistTilePitch(uint size, uint level) {
  return (size >> level) + 1u + 2u * kCubistTileGutter;
}

CUBIST_DS_FN uint cubistTileColumns(uint layerSize, uint size, uint level) {
  return (layerSize >> level) / cubistTilePitch(size, level);
}

// Texel of the tile's (0, 0) at mip level `level` of its layer.
CUBIST_DS_FN void cubistTileOrigin(CUBIST_DS_IN(CubistTile) tile, uint level,
                                   CUBIST_DS_OUT(uint) x, CUBIST_DS_OUT(uint) y) {
  uint pitch = cubistTilePitch(tile.size, level);
  uint columns = cubistTileColumns(tile.layerSize, tile.size, level);
  x = (tile.slot % columns) * pitch + kCubistTileGutter;
  y = (tile.slot / columns) * pitch + kCubistTileGutter;
}

CUBIST_DS_FN uint cubistClampTileLevel(CUBIST_DS_IN(CubistTile) tile, uint level) {
  return level < tile.levels ? level : tile.levels - 1u;
}

// The coarsest tile level whose resolution is still at least `tessLevel` (level 0 when the
// tessellation is finer than the tile).
CUBIST_DS_FN uint cubistDisplacementLevelForTessLevel(CUBIST_DS_IN(CubistTile) tile,
                                                      float tessLevel) {
  uint m = 0u;
  while (m + 1u < tile.levels && float(tile.size >> (m + 1u)) >= tessLevel) m += 1u;
  return m;
}

// One axis: tile-local indices i0, i1 and the weight f of i1 for the canonical parameter s
// in [0, 1] at resolution r. Reversed: s runs against the tile's index, so canonical texel k
// is tile texel r - k.
CUBIST_DS_FN void cubistTileAxis(float s, uint r, bool reversed, CUBIST_DS_OUT(uint) i0,
                                 CUBIST_DS_OUT(uint) i1, CUBIST_DS_OUT(float) f) {
  s = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
  float c = s * float(r);
  float k = floor(c);
  float last = float(r) - 1.0f;
  if (k > last) k = last;
  f = c - k;
  uint ki = uint(k);
  if (reversed) {
    i0 = r - ki;
    i1 = r - ki - 1u;
  } else {
    i0 = ki;
    i1 = ki + 1u;
  }
}

CUBIST_DS_FN bool cubistTileEdgeReversed(uint edgeFlags, int edge) {
  return ((edgeFlags >> uint(edge)) & 1u) != 0u;
}

// Taps for the point of edge `edge` (0: v = 0, 1: u = 1, 2: v = 1, 3: u = 0) at canonical
// parameter s (0 at the edge's lower vertex id): a 1D blend of two edge texels in canonical
// order, (x0, y0) then (x1, y0) with weight fx and fy = 0 on edges 0 and 2, (x0, y0) then
// (x0, y1) with weight fy and fx = 0 on edges 1 and 3. cubistBlendTaps evaluates both with
// the same cubistLerp, so either face of an edge computes the same expression.
CUBIST_DS_FN CubistTaps cubistDisplacementEdgeTaps(CUBIST_DS_IN(CubistTile) tile, int edge,
                                                   float s, uint level) {
  CubistTaps taps;
  taps.level = cubistClampTileLevel(tile, level);
  uint r = cubistTileResolution(tile.size, taps.level);
  uint ox;
  uint oy;
  cubistTileOrigin(tile, taps.level, ox, oy);
  bool reversed = cubistTileEdgeReversed(tile.edgeFlags, edge);
  uint a;
  uint b;
  float f;
  cubistTileAxis(s, r, reversed, a, b, f);
  if (edge == 0 || edge == 2) {
    uint y = edge == 0 ? oy : oy + r;
    taps.x0 = ox + a;
    taps.x1 = ox + b;
    taps.y0 = y;
    taps.y1 = y;
    taps.fx = f;
    taps.fy = 0.0f;
  } else {
    uint x = edge == 3 ? ox : ox + r;
    taps.x0 = x;
    taps.x1 = x;
    taps.y0 = oy + a;
    taps.y1 = oy + b;
    taps.fx = 0.0f;
    taps.fy = f;
  }
  return taps;
}

// Taps for (u, v) in [0, 1]^2 at tile level `level` (clamped to the tile's levels).
CUBIST_DS_FN CubistTaps cubistDisplacementTaps(CUBIST_DS_IN(CubistTile) tile, float u, float v,
                                               uint level) {
  int edge = -1;
  float w = 0.0f;
  if (v == 0.0f) {
    edge = 0;
    w = u;
  } else if (v == 1.0f) {
    edge = 2;
    w = u;
  } else if (u == 0.0f) {
    edge = 3;
    w = v;
  } else if (u == 1.0f) {
    edge = 1;
    w = v;
  }
  if (edge >= 0) {
    float s = cubistTileEdgeReversed(tile.edgeFlags, edge) ? 1.0f - w : w;
    return cubistDisplacementEdgeTaps(tile, edge, s, level);
  }
  CubistTaps taps;
  taps.level = cubistClampTileLevel(tile, level);
  uint r = cubistTileResolution(tile.size, taps.level);
  uint ox;
  uint oy;
  cubistTileOrigin(tile, taps.level, ox, oy);
  uint i0;
  uint i1;
  uint j0;
  uint j1;
  cubistTileAxis(u, r, false, i0, i1, taps.fx);
  cubistTileAxis(v, r, false, j0, j1, taps.fy);
  taps.x0 = ox + i0;
  taps.x1 = ox + i1;
  taps.y0 = oy + j0;
  taps.y1 = oy + j1;
  return taps;
}

// (1 - f) a + f b; a itself at f = 0 and b at f = 1 (bits, signed zeros included, and
// whatever the other texel holds).
CUBIST_DS_FN vec3 cubistLerp(CUBIST_DS_IN(vec3) a, CUBIST_DS_IN(vec3) b, float f) {
  if (f == 0.0f) return a;
  if (f == 1.0f) return b;
  CUBIST_DS_PRECISE vec3 value = (1.0f - f) * a + f * b;
  return value;
}

// The bilinear blend of the four taps. Where one weight is exactly 0 (every point on a tile
// edge, and texel rows / columns inside) it is one cubistLerp of the other pair, so that the
// two faces of an edge evaluate the same expression on the same texels and weight.
CUBIST_DS_FN vec3 cubistBlendTaps(CUBIST_DS_IN(vec3) t00, CUBIST_DS_IN(vec3) t10,
                                  CUBIST_DS_IN(vec3) t01, CUBIST_DS_IN(vec3) t11,
                                  CUBIST_DS_IN(CubistTaps) taps) {
  if (taps.fy == 0.0f) return cubistLerp(t00, t10, taps.fx);
  if (taps.fx == 0.0f) return cubistLerp(t00, t01, taps.fy);
  CUBIST_DS_PRECISE vec3 row0 = (1.0f - taps.fx) * t00 + taps.fx * t10;
  CUBIST_DS_PRECISE vec3 row1 = (1.0f - taps.fx) * t01 + taps.fx * t11;
  CUBIST_DS_PRECISE vec3 value = (1.0f - taps.fy) * row0 + taps.fy * row1;
  return value;
}

// The same blend of one channel (normal displacement): each component of the vec3 blend is
// this expression.
CUBIST_DS_FN float cubistBlendTapsScalar(float t00, float t10, float t01, float t11,
                                         CUBIST_DS_IN(CubistTaps) taps) {
  return cubistBlendTaps(vec3(t00), vec3(t10), vec3(t01), vec3(t11), taps).x;
}

// The displaced surface point from the ACC position p and unit normal n (patch_eval.h's
// cubistEvalPatch) and the blended displacement.
CUBIST_DS_FN vec3 cubistApplyVectorDisplacement(CUBIST_DS_IN(vec3) p, CUBIST_DS_IN(vec3) d) {
  CUBIST_DS_PRECISE vec3 q = p + d;
  return q;
}

CUBIST_DS_FN vec3 cubistApplyNormalDisplacement(CUBIST_DS_IN(vec3) p, CUBIST_DS_IN(vec3) n,
                                                float h) {
  CUBIST_DS_PRECISE vec3 q = p + h * n;
  return q;
}

// mode is kCubistDisplacementVector (d used) or kCubistDisplacementNormal (d.x used as h).
CUBIST_DS_FN vec3 cubistApplyDisplacement(uint mode, CUBIST_DS_IN(vec3) p, CUBIST_DS_IN(vec3) n,
                                          CUBIST_DS_IN(vec3) d) {
  if (mode == kCubistDisplacementNormal) return cubistApplyNormalDisplacement(p, n, d.x);
  return cubistApplyVectorDisplacement(p, d);
}

// Morph-target blending (docs/design/pipeline.md): with the base displacement d (= B_0) and up
// to four targets' displacements b0..b3 sampled at the same taps, and weights w (0 for unused
// targets), (1 - sum w) d + sum w_i b_i: the weights blend between the base mesh's
// displacement and the targets'. One float expression in a fixed order, the same on both
// faces of an edge, so shared-edge vertices stay bit-identical.
CUBIST_DS_FN vec3 cubistMorphBlend(CUBIST_DS_IN(vec3) d, CUBIST_DS_IN(vec4) w, CUBIST_DS_IN(vec3) b0,
                                   CUBIST_DS_IN(vec3) b1, CUBIST_DS_IN(vec3) b2, CUBIST_DS_IN(vec3) b3) {
  CUBIST_DS_PRECISE float rest = 1.0f - (((w.x + w.y) + w.z) + w.w);
  CUBIST_DS_PRECISE vec3 q = (((rest * d + w.x * b0) + w.y * b1) + w.z * b2) + w.w * b3;
  return q;
}

// Per-texel morph weights (asset.h): the global weights w scaled by the targets' painted
// weights m, sampled at the same taps as the displacements (1 for a target without any), so
// the blend above gets w_i m_i(u, v). One exact product per target: shared-edge vertices stay
// bit-identical, and a target whose m is 1 keeps w_i exactly.
CUBIST_DS_FN vec4 cubistMaskedMorphWeights(CUBIST_DS_IN(vec4) w, CUBIST_DS_IN(vec4) m) {
  CUBIST_DS_PRECISE vec4 q = w * m;
  return q;
}

#ifndef CUBIST_GLSL
}  // namespace cubist::displacement_sampling
#undef CUBIST_DS_FN
#undef CUBIST_DS_IN
#undef CUBIST_DS_OUT
#undef CUBIST_DS_PRECISE

// ---- The CPU side (engine/src/displacement_sampling.cpp), C++ only ----
namespace cubist {

struct Asset;
struct AccPatches;

// IEEE 754 binary16 <-> binary32, round to nearest even (overflow to infinity, subnormals
// kept, NaN stays NaN).
uint16_t floatToHalf(float value);
float halfToFloat(uint16_t half);

// The asset's displacement of `face` at (u, v) and tile level `level` (clamped), through
// cubistDisplacementTaps and cubistBlendTaps on the stored halves: exactly what the shader
// computes. Normal mode gives (h, 0, 0). Asserts that the asset has displacement.
glm::vec3 sampleDisplacement(const Asset& asset, uint32_t face, float u, float v, uint32_t level);
// The stored normal map at the same taps (not renormalised).
glm::vec3 sampleNormalMap(const Asset& asset, uint32_t face, float u, float v, uint32_t level);
// The reconstructed surface point: the ACC patch (patches built from asset.base with
// buildAccPatches) evaluated at (u, v), plus the sampled displacement by the asset's mode.
glm::vec3 displacedPosition(const Asset& asset, const AccPatches& patches, uint32_t face, float u,
                            float v, uint32_t level);

// Morph weights for up to four of the asset's morph targets (by index into
// Asset::morphTargets); unused slots have weight 0.
struct MorphBlend {
  uint32_t count = 0;
  uint32_t targets[4] = {0, 0, 0, 0};
  glm::vec4 weights{0.0f};
};
// displacedPosition with the displacement cubistMorphBlend(D, w, B_0..B_3), every array at
// the same taps, w scaled by the targets' per-texel weights where they have them
// (cubistMaskedMorphWeights): what the evaluation shader computes with morph weights (scale
// 1). Needs vector displacement.
glm::vec3 displacedPosition(const Asset& asset, const AccPatches& patches, uint32_t face, float u,
                            float v, uint32_t level, const MorphBlend& morph);

}  // namespace cubist
#endif

#endif  // CUBIST_ENGINE_DISPLACEMENT_SAMPLING_H
