#version 450
// ACC patch pipelines, evaluation stage: evaluates the face's Regular (bicubic Bezier) or
// Gregory patch with the engine's patch_eval.h, the same source the CPU evaluator runs.
//
// Build variants (shaders/CMakeLists.txt compiles this file once per set of defines):
//   CUBIST_SPACING_EQUAL  equal_spacing instead of fractional_odd_spacing
//   CUBIST_CAPTURE        also append every evaluated vertex to the capture buffer (tests)
//   CUBIST_BILINEAR       a bare bilinear patch through the four corners, no displacement
//                         (benchmark baseline)
//
// Displacement (specialization constant kDisplacement): the face's tile, decoded from the
// texel buffer and blended with the engine's displacement_sampling.h (four taps) at the
// density of the tessellation: the edge's own outer level on an edge (two texels at the
// edge's level), the larger inner level inside. Vector displacement adds p + S d, S the
// displacement scale; an edge's texels are shared bit for bit and decode exactly, the edge
// taps use the canonical s, so displaced shared-edge vertices stay bit-identical (normal
// mode, p + S h n, does not: the ACC normal differs across edges). Morph targets
// (PatchConstants::morphWeights not all 0; vector mode): p + S ((1 - sum w) D + sum w_i B_i),
// every B_i through the same taps, each w_i scaled by the target's per-texel weights at those
// taps where it has them. The shading normal is the displaced surface's, from the ACC
// derivatives and the displacement's gradient in the face's own texel cell.
//
// Watertightness: on a patch edge (u or v exactly 0 or 1) the position comes from
// cubistEvalEdge at a canonical parameter s that both faces of the edge compute as the same
// float: with equal spacing from the integer segment index, which both sides recover exactly;
// with fractional-odd spacing as the mirrored parameter snapped to multiples of 2^-16 (see
// cubistCanonicalS below). The edge's four control points are identical floats in both
// faces, and the edge curve is evaluated `precise`, so the two positions are bit-identical.
#extension GL_GOOGLE_include_directive : require
#define CUBIST_GLSL 1
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/patch_eval.h"
#include "cubist/shaders/patch_interface.h"

#ifdef CUBIST_SPACING_EQUAL
layout(quads, equal_spacing, ccw) in;
#else
layout(quads, fractional_odd_spacing, ccw) in;
#endif

layout(push_constant) uniform Push { PatchConstants pc; };
layout(constant_id = CUBIST_SPEC_DISPLACEMENT) const bool kDisplacement = false;
// The list's patch kind: each list has its own pipeline, so the evaluation is compiled for
// one kind (a SIMD shader compiler would otherwise run under masks whatever a patch is).
layout(constant_id = CUBIST_SPEC_GREGORY) const bool kGregory = false;

layout(location = 0) in vec3 inPoint[];
layout(location = 1) patch in uvec4 inRecord;

#ifndef CUBIST_BILINEAR
layout(std430, set = 0, binding = CUBIST_BINDING_TILES) readonly buffer Tiles { uint tileWords[]; };
layout(std430, set = 0, binding = CUBIST_BINDING_TEXELS) readonly buffer Texels { uint texels[]; };
#endif

layout(location = 0) out vec3 outNormal;
layout(location = 1) flat out uvec4 outRecord;
layout(location = 2) out vec2 outUv;
layout(location = 3) out float outHeat;  // the heat colourings' value (0 otherwise)

#ifdef CUBIST_CAPTURE
layout(std430, set = 0, binding = CUBIST_BINDING_CAPTURE) buffer Capture {
  uint captureCount;
  uint captureCapacity;
  uint capturePad0;
  uint capturePad1;
  CapturedVertex captured[];
};
#endif

#ifndef CUBIST_BILINEAR
// One run's level as the taps read it: the header and biases loaded once, where the level's
// values start, and its resolution (displacement_sampling.h, "Storage").
struct CubistRunLevel {
  uint data;  // the run's first value word
  uint bits;
  uint mask;
  int exponent;
  vec3 bias;
  uint start;  // values before the level
  uint r;
  uint channels;
};

CubistRunLevel cubistOpenRun(uint run, uint channels, uint size, uint level) {
  uint header = texels[run];
  CubistRunLevel l;
  l.data = run + 1u + channels;
  l.bits = cubistTileValueBits(header);
  l.mask = (1u << l.bits) - 1u;
  l.exponent = cubistTileExponent(header);
  l.bias = vec3(0.0);
  for (uint c = 0u; c < channels; ++c) l.bias[c] = uintBitsToFloat(texels[run + 1u + c]);
  l.start = cubistTileLevelStart(size, level, channels);
  l.r = size >> level;
  l.channels = channels;
  return l;
}

// Texel (i, j) of the level (a 1-channel value as (v, 0, 0), as the CPU fetches it), decoded.
vec3 cubistFetchTexel(CubistRunLevel l, uint i, uint j) {
  vec3 value = vec3(0.0);
  for (uint c = 0u; c < l.channels; ++c) {
    uint bit = cubistTexelBit(l.start, l.r, l.channels, l.bits, i, j, c);
    uint q = (texels[l.data + (bit >> 5)] >> (bit & 31u)) & l.mask;
    value[c] = cubistDecodeTexel(l.bias[c], l.exponent, q);
  }
  return value;
}

struct CubistTexels {
  vec3 t00;
  vec3 t10;
  vec3 t01;
  vec3 t11;
};

// The four texels at the taps of face `face` in tile set `set` (an index of the header words).
CubistTexels cubistFetchTaps(uint set, uint channels, uint face, CubistTile tile, CubistTaps taps) {
  CubistRunLevel l = cubistOpenRun(texels[texels[set] + face], channels, tile.size, taps.level);
  CubistTexels t;
  t.t00 = cubistFetchTexel(l, taps.i0, taps.j0);
  t.t10 = cubistFetchTexel(l, taps.i1, taps.j0);
  t.t01 = cubistFetchTexel(l, taps.i0, taps.j1);
  t.t11 = cubistFetchTexel(l, taps.i1, taps.j1);
  return t;
}

// An edge's two texels (cubistDisplacementEdgeTaps: along i where fy is 0, along j where fx
// is), as the four cubistBlendTaps reads; the pair it does not read repeats them.
CubistTexels cubistFetchEdgeTaps(uint set, uint channels, uint face, CubistTile tile, CubistTaps taps) {
  CubistRunLevel l = cubistOpenRun(texels[texels[set] + face], channels, tile.size, taps.level);
  CubistTexels t;
  t.t00 = cubistFetchTexel(l, taps.i0, taps.j0);
  vec3 other = cubistFetchTexel(l, taps.i1, taps.j1);
  t.t10 = other;
  t.t01 = other;
  t.t11 = other;
  return t;
}

vec3 cubistBlend(CubistTexels t, CubistTaps taps) { return cubistBlendTaps(t.t00, t.t10, t.t01, t.t11, taps); }

// The drawn morph targets' weights at the taps: the global weights, each masked by the
// target's painted weights where it has them.
vec4 cubistMorphWeightsAt(uint face, CubistTile tile, CubistTaps taps) {
  vec4 weights = pc.morphWeights;
  if ((pc.list.w & CUBIST_PATCH_FLAG_MORPH_WEIGHTS) == 0u) return weights;
  vec4 painted = vec4(1.0);
  for (uint t = 0u; t < uint(CUBIST_MAX_MORPH_TARGETS); ++t)
    if (texels[CUBIST_TEXEL_SET_MORPH_WEIGHTS + t] != CUBIST_NO_SET)
      painted[t] = cubistBlend(cubistFetchTaps(CUBIST_TEXEL_SET_MORPH_WEIGHTS + t, 1u, face, tile, taps), taps).x;
  return cubistMaskedMorphWeights(weights, painted);
}

// Every texel of the taps blended with the morph targets' (each through the same taps; a
// target that is not drawn has weight 0 and reads the displacement's set).
CubistTexels cubistMorphedTexels(CubistTexels d, uint face, CubistTile tile, CubistTaps taps, vec4 weights) {
  CubistTexels b[CUBIST_MAX_MORPH_TARGETS];
  for (uint t = 0u; t < uint(CUBIST_MAX_MORPH_TARGETS); ++t) {
    uint set = texels[CUBIST_TEXEL_SET_MORPH + t] != CUBIST_NO_SET ? CUBIST_TEXEL_SET_MORPH + t : CUBIST_TEXEL_SET_DISPLACEMENT;
    b[t] = cubistFetchTaps(set, 3u, face, tile, taps);
  }
  CubistTexels m;
  m.t00 = cubistMorphBlend(d.t00, weights, b[0].t00, b[1].t00, b[2].t00, b[3].t00);
  m.t10 = cubistMorphBlend(d.t10, weights, b[0].t10, b[1].t10, b[2].t10, b[3].t10);
  m.t01 = cubistMorphBlend(d.t01, weights, b[0].t01, b[1].t01, b[2].t01, b[3].t01);
  m.t11 = cubistMorphBlend(d.t11, weights, b[0].t11, b[1].t11, b[2].t11, b[3].t11);
  return m;
}

// The morphed displacement at the taps: the four blended values, each the morph blend of the
// displacement's and the targets' values (cubistMorphBlend on the blended taps).
vec3 cubistMorphedDisplacement(vec3 sampled, uint face, CubistTile tile, CubistTaps taps, vec4 weights) {
  vec3 b[CUBIST_MAX_MORPH_TARGETS];
  for (uint t = 0u; t < uint(CUBIST_MAX_MORPH_TARGETS); ++t) {
    uint set = texels[CUBIST_TEXEL_SET_MORPH + t] != CUBIST_NO_SET ? CUBIST_TEXEL_SET_MORPH + t : CUBIST_TEXEL_SET_DISPLACEMENT;
    b[t] = cubistBlend(cubistFetchTaps(set, 3u, face, tile, taps), taps);
  }
  return cubistMorphBlend(sampled, weights, b[0], b[1], b[2], b[3]);
}
#endif

// The canonical parameter (0 at the edge's lower vertex id) of the tessellator's parameter w
// along patch edge `edge`.
//  - Equal spacing: the edge has n = ceil(level) equal segments and w is (up to the
//    tessellator's rounding, far below 1/2n) i/n; both faces recover their integer i, turn it
//    into the canonical index (n - i when reversed) and divide: the same two small integers,
//    the same quotient.
//  - Fractional-odd spacing: the segments are symmetric about the edge's midpoint, so the
//    other face's parameter is 1 - w in exact arithmetic. Mesa's tessellator (as the D3D11
//    reference tessellator it derives from) computes parameters in 16.16 fixed point and
//    mirrors them exactly, so w and 1 - w are multiples of 2^-16 and the snap below is the
//    identity: bit-identical. A tessellator whose two parameters differ by a few ulps still
//    snaps both to the same multiple of 2^-16 unless they straddle a half-step, which a
//    parameter off the 2^-16 grid can do (there the positions would differ by ~1e-5 of the
//    edge, not a visible crack); the crack test checks the lavapipe case bit for bit.
float cubistCanonicalS(uint edgeFlags, int edge, float w) {
  bool reversed = cubistEdgeReversed(edgeFlags, edge);
#ifdef CUBIST_SPACING_EQUAL
  float n = ceil(clamp(gl_TessLevelOuter[(edge + 1) % 4], 1.0, CUBIST_MAX_TESS_LEVEL));
  float i = round(w * n);
  return (reversed ? n - i : i) / n;
#else
  precise float s = reversed ? 1.0 - w : w;
  precise float snapped = round(s * 65536.0) * (1.0 / 65536.0);
  return snapped;
#endif
}

void main() {
  float u = gl_TessCoord.x;
  float v = gl_TessCoord.y;
  uint kind = kGregory ? kCubistPatchGregory : kCubistPatchRegular;
  uint edgeFlags = inRecord.y & 15u;
  vec3 cp[20];
  for (int i = 0; i < 20; ++i) cp[i] = inPoint[i];

  vec3 position;
  vec3 normal;
  vec3 shadingNormal;
  int edge = cubistBoundaryEdge(u, v);
  float s = -1.0;
  uint level = 0u;
#ifdef CUBIST_BILINEAR
  bool regular = kind == kCubistPatchRegular;
  vec3 c0 = cp[0];
  vec3 c1 = regular ? cp[3] : cp[5];
  vec3 c2 = regular ? cp[15] : cp[10];
  vec3 c3 = regular ? cp[12] : cp[15];
  position = mix(mix(c0, c1, u), mix(c3, c2, u), v);
  normal = normalize(cross(mix(c1 - c0, c2 - c3, v), mix(c3 - c0, c2 - c1, u)));
  shadingNormal = normal;
#else
  vec3 du;
  vec3 dv;
  cubistEvalPatchInterior(kind, cp, u, v, position, normal, du, dv);
  shadingNormal = normal;
  if (edge >= 0) {
    s = cubistCanonicalS(edgeFlags, edge, (edge == 0 || edge == 2) ? u : v);
    position = cubistEvalEdge(kind, edgeFlags, cp, edge, s);
  }
  if (kDisplacement) {
    uint face = inRecord.x;
    CubistTile tile = cubistUnpackTile(tileWords[face]);
    bool normalMode = (pc.list.w & CUBIST_PATCH_FLAG_NORMAL_MODE) != 0u;
    uint mode = normalMode ? kCubistDisplacementNormal : kCubistDisplacementVector;
    uint channels = normalMode ? 1u : 3u;
    float density = edge >= 0 ? gl_TessLevelOuter[(edge + 1) % 4] : max(gl_TessLevelInner[0], gl_TessLevelInner[1]);
    // The face's own cell around (u, v): the taps inside, and the shading normal's everywhere.
    CubistTaps cell = cubistCellTaps(tile, u, v, density);
    CubistTexels g = cubistFetchTaps(CUBIST_TEXEL_SET_DISPLACEMENT, channels, face, tile, cell);
    CubistTaps taps = cell;
    CubistTexels t = g;
    if (edge >= 0) {  // an edge's two texels at the edge's own level (displacement_sampling.h)
      taps = cubistDisplacementEdgeTaps(tile, edge, s, density);
      t = cubistFetchEdgeTaps(CUBIST_TEXEL_SET_DISPLACEMENT, channels, face, tile, taps);
    }
    level = taps.level;
    bool morphed = pc.morphWeights != vec4(0.0);
    vec4 weights = morphed ? cubistMorphWeightsAt(face, tile, taps) : vec4(0.0);
    vec3 sampled = cubistBlend(t, taps);
    precise vec3 d;
    if (morphed) {
      d = pc.headlight.w * cubistMorphedDisplacement(sampled, face, tile, taps, weights);  // morph targets
    } else {
      d = pc.headlight.w * sampled;
    }
    position = cubistApplyDisplacement(mode, position, normal, d);
    if (morphed) g = cubistMorphedTexels(g, face, tile, cell, weights);
    vec3 gu;
    vec3 gv;
    cubistBlendTapsGradient(g.t00, g.t10, g.t01, g.t11, cell, gu, gv);
    shadingNormal = cubistDisplacedNormal(mode, du, dv, normal, pc.headlight.w * gu, pc.headlight.w * gv);
  }
#endif

  outHeat = 0.0;
#ifndef CUBIST_BILINEAR
  // A heat colouring: the measure's texels at the displacement's taps (displacement on or off).
  uint colorMode = pc.list.w & 255u;
  if (colorMode >= CUBIST_PATCH_COLOR_ANGLE && colorMode <= CUBIST_PATCH_COLOR_DISTANCE) {
    uint set = CUBIST_TEXEL_SET_HEAT + (colorMode - CUBIST_PATCH_COLOR_ANGLE);
    if (texels[set] != CUBIST_NO_SET) {
      uint face = inRecord.x;
      CubistTile tile = cubistUnpackTile(tileWords[face]);
      float density = edge >= 0 ? gl_TessLevelOuter[(edge + 1) % 4] : max(gl_TessLevelInner[0], gl_TessLevelInner[1]);
      CubistTaps taps = edge >= 0 ? cubistDisplacementEdgeTaps(tile, edge, s, density) : cubistCellTaps(tile, u, v, density);
      CubistTexels t = edge >= 0 ? cubistFetchEdgeTaps(set, 1u, face, tile, taps) : cubistFetchTaps(set, 1u, face, tile, taps);
      outHeat = cubistBlend(t, taps).x;
    }
  }
#endif

#ifdef CUBIST_CAPTURE
  uint slot = atomicAdd(captureCount, 1u);
  if (slot < captureCapacity) {
    captured[slot] = CapturedVertex(inRecord.x, edge, u, v, s, position.x, position.y, position.z, level, normal.x,
                                    normal.y, normal.z);
  }
#endif

  outNormal = shadingNormal;
  outRecord = inRecord;
  outUv = vec2(u, v);
  gl_Position = pc.viewProjection * vec4(position, 1.0);
}
