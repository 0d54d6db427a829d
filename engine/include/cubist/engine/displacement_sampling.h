#ifndef CUBIST_ENGINE_DISPLACEMENT_SAMPLING_H
#define CUBIST_ENGINE_DISPLACEMENT_SAMPLING_H
// The one source of truth for addressing, decoding and sampling the per-face displacement
// tiles of an asset (and of its morph targets and their painted weights). Like patch_eval.h it
// compiles as C++ (engine's CPU reconstruction, sampleDisplacement at the end of this file) and
// as GLSL (a shader does `#define CUBIST_GLSL 1` and includes it with
// GL_GOOGLE_include_directive), so the CPU and the GPU compute the same texel addresses,
// decoded values, weights and sums in the same order. docs/design/displacement.md gives the
// reasoning; docs/asset-format.md the bytes.
//
// Tiles. Every base face f has its own tile resolution R_f = 2^k, 4 <= R_f <= 64, chosen by the
// baker from the detail the face needs. Texel-CORNER sampling: texel (i, j) of a level-m tile
// (resolution r = R_f >> m) holds the value at (u, v) = (i / r, j / r), i, j = 0..r; i runs
// along u (corner 0 -> 1), j along v (corner 0 -> 3), with the face's (u,v) convention of
// patch_eval.h. The boundary rows and columns lie on the face's edges and corners. A tile has
// cubistTileLevelCount(R_f) levels, R_f, R_f / 2, ... down to kCubistTileMinResolution.
//
// Edges of mixed resolution. Edge k of a face has its own resolution E_k = min(R_f, R_g) over
// the two faces f, g that share it, and an edge mip chain E_k, E_k / 2, ... (>= 4). At tile
// level m, where the face's resolution r = R_f >> m is at most E_k, the tile's row along edge
// k holds that edge's chain at resolution r, bit for bit the same in both faces; where r is
// above E_k the row holds the edge's finest values linearly interpolated (for the interior
// samples next to it; no edge sample reads it). A point ON an edge is always sampled from a
// level whose resolution the edge has, chosen from the edge's density alone
// (cubistDisplacementEdgeTaps), so both faces read the same texels. Corner texels hold the
// vertex's one value at every level of every face.
//
// Storage. A tile set (the displacement, each morph target, each target's weights) is one
// array of 32-bit words: per face, a run of words at the face's offset: a header word
// (bits 0-1: the value width, 4, 8 or 16 bits; bits 8-15: the exponent e + 128 of the set's
// quantisation step 2^e), then one IEEE float bias per channel, then the quantised values of
// every level (level 0 first; row j, texel i, channel c) packed low bits first, back to back
// across levels, the last word zero-padded. A value q decodes to bias_c + 2^e * q. The bias
// is a multiple of 2^e and every decoded value is k * 2^e with |k| < 2^23, so the decoding is
// exact in float on both sides: a shared texel, quantised once on the set's one grid, decodes
// to the same float in every face whatever its bias or width. No texel of the set is unused:
// a set is as large as its tiles and their mips. Values are fetched with plain loads and
// blended here (cubistBlendTaps); there is no hardware filtering to keep bit-identical.
//
// Watertightness. A point on edge k (u or v exactly 0 or 1; edges as in patch_eval.h) is
// sampled by a 1D interpolation of that edge's texels read in its canonical direction: the
// canonical parameter s = w or 1 - w by bit k of the edge flags (AccPatch::edgeFlags). Two
// faces that give complementary parameters (exact for any k / 2^m) fetch the same two
// decoded values with the same weight and blend them with the same float expression: the
// same displacement bit for bit. Vector mode adds it to the ACC position, which patch_eval.h
// makes bit-identical on shared edges, so p + d matches exactly. A caller whose parameters
// are not exactly complementary computes the canonical s itself and calls
// cubistDisplacementEdgeTaps. In normal mode the ACC normal n is not shared bit for bit across
// an edge (ACC-2 normals are only approximately continuous), so p + h * n can open cracks of
// size |h| * |n_f - n_g|: use vector mode (the default) where exact closure matters.

#ifdef CUBIST_GLSL
#define CUBIST_DS_FN
#define CUBIST_DS_IN(T) in T
#define CUBIST_DS_OUT(T) out T
#define CUBIST_DS_PRECISE precise
#define cubistExp2(e) ldexp(1.0, e)
#else
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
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
using std::sqrt;
using glm::cross;
using glm::dot;
inline float cubistExp2(int e) { return std::ldexp(1.0f, e); }
#endif

const uint kCubistDisplacementVector = 0u;  // 3 channels d: p + d
const uint kCubistDisplacementNormal = 1u;  // 1 channel h: p + h * n
const uint kCubistTileMinResolution = 4u;
const uint kCubistTileMaxResolution = 64u;

// A face's tile, unpacked from its geometry word (asset chunk DTIL, one u32 per face):
// bits 0-2 log2 R, bits 3-6 edge flags, bits 8-19 log2 E_k of edges 0..3 (3 bits each).
struct CubistTile {
  uint size;       // R: tile resolution in quads at level 0, a power of two
  uint levels;     // tile mip levels: cubistTileLevelCount(size)
  uint edgeFlags;  // bit k: edge k runs from the higher to the lower vertex id (AccPatch)
  uint edgeSizes;  // bits 3k..3k+2: log2 of edge k's resolution E_k
};

// The four texels to read (tile level `level`, tile-local indices) and the blend weights:
// value = cubistBlendTaps(t00, t10, t01, t11, taps) where t00 is texel (i0, j0), t10 (i1, j0),
// t01 (i0, j1), t11 (i1, j1).
struct CubistTaps {
  uint level;
  uint r;  // the tile's resolution at that level
  uint i0;
  uint j0;
  uint i1;
  uint j1;
  float fx;  // weight of the i1 column
  float fy;  // weight of the j1 row
};

CUBIST_DS_FN uint cubistLog2(uint x) {
  uint k = 0u;
  while ((x >> (k + 1u)) != 0u) k += 1u;
  return k;
}

CUBIST_DS_FN uint cubistTileLevelCount(uint size) {
  uint levels = 1u;
  while ((size >> levels) >= kCubistTileMinResolution) levels += 1u;
  return levels;
}

CUBIST_DS_FN uint cubistPackTile(uint size, uint edgeFlags, uint e0, uint e1, uint e2, uint e3) {
  return cubistLog2(size) | ((edgeFlags & 15u) << 3) | (cubistLog2(e0) << 8) | (cubistLog2(e1) << 11) |
         (cubistLog2(e2) << 14) | (cubistLog2(e3) << 17);
}

CUBIST_DS_FN CubistTile cubistUnpackTile(uint word) {
  CubistTile tile;
  tile.size = 1u << (word & 7u);
  tile.levels = cubistTileLevelCount(tile.size);
  tile.edgeFlags = (word >> 3) & 15u;
  tile.edgeSizes = (word >> 8) & 4095u;
  return tile;
}

CUBIST_DS_FN uint cubistTileEdgeSize(CUBIST_DS_IN(CubistTile) tile, int edge) {
  return 1u << ((tile.edgeSizes >> (3u * uint(edge))) & 7u);
}

CUBIST_DS_FN uint cubistTileResolution(uint size, uint level) { return size >> level; }

// Values (texels x channels) before level `level` of a tile: where that level starts.
CUBIST_DS_FN uint cubistTileLevelStart(uint size, uint level, uint channels) {
  uint start = 0u;
  for (uint m = 0u; m < level; ++m) {
    uint r = size >> m;
    start += (r + 1u) * (r + 1u) * channels;
  }
  return start;
}

// Words of a tile's run in a set: header, biases, and the packed values of every level.
CUBIST_DS_FN uint cubistTileWords(uint size, uint channels, uint bits) {
  uint values = cubistTileLevelStart(size, cubistTileLevelCount(size), channels);
  return 1u + channels + (values * bits + 31u) / 32u;
}

// The header word and its parts. Widths: code 0 -> 4 bits, 1 -> 8, 2 -> 16.
CUBIST_DS_FN uint cubistTileHeader(uint bitsCode, int exponent) {
  return (bitsCode & 3u) | (uint(exponent + 128) << 8);
}
CUBIST_DS_FN uint cubistTileValueBits(uint header) { return 4u << (header & 3u); }
CUBIST_DS_FN int cubistTileExponent(uint header) { return int((header >> 8) & 255u) - 128; }

// Where value (i, j, c) of `level` sits: the word after the tile's first texel word and the
// bit shift within it. Values never straddle words (widths divide 32).
CUBIST_DS_FN uint cubistTexelBit(uint levelStart, uint r, uint channels, uint bits, uint i, uint j, uint c) {
  return (levelStart + (j * (r + 1u) + i) * channels + c) * bits;
}
CUBIST_DS_FN void cubistTexelAddress(uint size, uint channels, uint bits, uint level, uint i, uint j, uint c,
                                     CUBIST_DS_OUT(uint) word, CUBIST_DS_OUT(uint) shift) {
  uint bit = cubistTexelBit(cubistTileLevelStart(size, level, channels), size >> level, channels, bits, i, j, c);
  word = bit >> 5;
  shift = bit & 31u;
}

// bias + 2^exponent * q, exact (see "Storage").
CUBIST_DS_FN float cubistDecodeTexel(float bias, int exponent, uint q) {
  CUBIST_DS_PRECISE float scaled = float(q) * cubistExp2(exponent);
  CUBIST_DS_PRECISE float value = bias + scaled;
  return value;
}

// The coarsest level of a chain of `levels` levels from `size` whose resolution is still at
// least `density` (level 0 when the density is above the finest).
CUBIST_DS_FN uint cubistLevelForDensity(uint size, float density) {
  uint levels = cubistTileLevelCount(size);
  uint m = 0u;
  while (m + 1u < levels && float(size >> (m + 1u)) >= density) m += 1u;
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
// parameter s (0 at the edge's lower vertex id), for the edge's tessellation density: the
// edge's own level for that density (from E_k alone, so both faces agree), at the tile level
// of the same resolution. A 1D blend of two edge texels in canonical order, (i0, j0) then
// (i1, j0) with weight fx and fy = 0 on edges 0 and 2, (i0, j0) then (i0, j1) with weight fy
// and fx = 0 on edges 1 and 3; cubistBlendTaps evaluates both with the same cubistLerp.
CUBIST_DS_FN CubistTaps cubistDisplacementEdgeTaps(CUBIST_DS_IN(CubistTile) tile, int edge, float s,
                                                   float density) {
  uint edgeSize = cubistTileEdgeSize(tile, edge);
  uint r = edgeSize >> cubistLevelForDensity(edgeSize, density);
  CubistTaps taps;
  taps.level = cubistLog2(tile.size) - cubistLog2(r);
  taps.r = r;
  bool reversed = cubistTileEdgeReversed(tile.edgeFlags, edge);
  uint a;
  uint b;
  float f;
  cubistTileAxis(s, r, reversed, a, b, f);
  if (edge == 0 || edge == 2) {
    uint j = edge == 0 ? 0u : r;
    taps.i0 = a;
    taps.i1 = b;
    taps.j0 = j;
    taps.j1 = j;
    taps.fx = f;
    taps.fy = 0.0f;
  } else {
    uint i = edge == 3 ? 0u : r;
    taps.i0 = i;
    taps.i1 = i;
    taps.j0 = a;
    taps.j1 = b;
    taps.fx = 0.0f;
    taps.fy = f;
  }
  return taps;
}

// The face's own bilinear cell around (u, v) at its level for the density, even on an edge
// (where cubistDisplacementTaps would take the edge's 1D taps): for the shading normal, and
// the same taps as cubistDisplacementTaps everywhere inside.
CUBIST_DS_FN CubistTaps cubistCellTaps(CUBIST_DS_IN(CubistTile) tile, float u, float v, float density) {
  CubistTaps taps;
  taps.level = cubistLevelForDensity(tile.size, density);
  taps.r = cubistTileResolution(tile.size, taps.level);
  cubistTileAxis(u, taps.r, false, taps.i0, taps.i1, taps.fx);
  cubistTileAxis(v, taps.r, false, taps.j0, taps.j1, taps.fy);
  return taps;
}

// Taps for (u, v) in [0, 1]^2 at the density `density` (texels per face side wanted): on an
// edge as cubistDisplacementEdgeTaps, inside at the tile's own level for that density.
CUBIST_DS_FN CubistTaps cubistDisplacementTaps(CUBIST_DS_IN(CubistTile) tile, float u, float v, float density) {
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
    return cubistDisplacementEdgeTaps(tile, edge, s, density);
  }
  return cubistCellTaps(tile, u, v, density);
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

// The derivatives along u and v of the bilinear blend at interior taps (not an edge's): for the
// shading normal of the displaced surface, which needs no bit-identical edges.
CUBIST_DS_FN void cubistBlendTapsGradient(CUBIST_DS_IN(vec3) t00, CUBIST_DS_IN(vec3) t10, CUBIST_DS_IN(vec3) t01,
                                          CUBIST_DS_IN(vec3) t11, CUBIST_DS_IN(CubistTaps) taps,
                                          CUBIST_DS_OUT(vec3) du, CUBIST_DS_OUT(vec3) dv) {
  float r = float(taps.r);
  du = r * ((1.0f - taps.fy) * (t10 - t00) + taps.fy * (t11 - t01));
  dv = r * ((1.0f - taps.fx) * (t01 - t00) + taps.fx * (t11 - t10));
}

// The displaced surface's unit normal from the ACC derivatives pu, pv and normal n and the
// displacement d with its derivatives ddu, ddv (vector mode: p + d; normal mode: p + h n with
// h = d.x, n's own derivatives left out). Normals come from the displacement itself: an asset
// stores no normal map.
CUBIST_DS_FN vec3 cubistDisplacedNormal(uint mode, CUBIST_DS_IN(vec3) pu, CUBIST_DS_IN(vec3) pv, CUBIST_DS_IN(vec3) n,
                                        CUBIST_DS_IN(vec3) ddu, CUBIST_DS_IN(vec3) ddv) {
  vec3 tu = mode == kCubistDisplacementNormal ? pu + ddu.x * n : pu + ddu;
  vec3 tv = mode == kCubistDisplacementNormal ? pv + ddv.x * n : pv + ddv;
  vec3 c = cross(tu, tv);
  float len2 = dot(c, c);
  if (!(len2 > 1e-30f)) return n;
  c = c * (1.0f / sqrt(len2));
  return dot(c, n) < 0.0f ? -c : c;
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

// A tile set's value (i, j, c) of `level` of face `face`, decoded (displacement_sampling.h,
// "Storage"); asserts that the address lies in the set.
struct AssetTileSet;
float tileValue(const AssetTileSet& set, const displacement_sampling::CubistTile& tile, uint32_t face, uint32_t level, uint32_t i,
                uint32_t j, uint32_t c);

// The asset's displacement of `face` at (u, v) for the tessellation density `density` (the
// level of the face, or on an edge of the edge, whose resolution is the coarsest still at
// least the density), through cubistDisplacementTaps and cubistBlendTaps on the decoded
// values: exactly what the shader computes. Normal mode gives (h, 0, 0). Asserts that the
// asset has displacement.
glm::vec3 sampleDisplacement(const Asset& asset, uint32_t face, float u, float v, float density);
// The reconstructed surface point: the ACC patch (patches built from asset.base with
// buildAccPatches) evaluated at (u, v), plus the sampled displacement by the asset's mode.
glm::vec3 displacedPosition(const Asset& asset, const AccPatches& patches, uint32_t face, float u,
                            float v, float density);
// The shading normal the evaluation shader computes there (cubistDisplacedNormal).
glm::vec3 displacedNormal(const Asset& asset, const AccPatches& patches, uint32_t face, float u, float v,
                          float density);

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
                            float v, float density, const MorphBlend& morph);

}  // namespace cubist
#endif

#endif  // CUBIST_ENGINE_DISPLACEMENT_SAMPLING_H
