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
// Displacement (specialization constant kDisplacement): the asset's tile of the face, sampled
// with the engine's displacement_sampling.h (four texelFetch taps, blended in the shader) at
// the tile level that matches the tessellation density: the edge's own outer level on an
// edge, the larger inner level inside. Vector displacement adds p + S d, S the displacement
// scale; the tile's edge texels are shared bit for bit, the edge taps use the canonical s,
// so displaced shared-edge vertices stay bit-identical (scalar mode, p + S h n, does not:
// the ACC normal differs across edges). Morph targets (PatchConstants::morphWeights not all
// 0; vector mode): p + S ((1 - sum w) D + sum w_i B_i), every B_i through the same taps, each
// w_i scaled by the target's per-texel weights at those taps where it has them.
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
// With displacement: the shading normal from the normal map at the vertex, with the
// displacement's taps (else patch.frag samples it per pixel, or the ACC normal is used).
layout(constant_id = CUBIST_SPEC_VERTEX_NORMAL_MAP) const bool kVertexNormalMap = false;

layout(location = 0) in vec3 inPoint[];
layout(location = 1) patch in uvec4 inRecord;

#ifndef CUBIST_BILINEAR
layout(std430, set = 0, binding = CUBIST_BINDING_TILES) readonly buffer Tiles { CubistTile tiles[]; };
layout(set = 0, binding = CUBIST_BINDING_DISPLACEMENT) uniform sampler2DArray displacementMap;
layout(set = 0, binding = CUBIST_BINDING_NORMALS) uniform sampler2DArray normalMap;
layout(set = 0, binding = CUBIST_BINDING_MORPH) uniform sampler2DArray morphMap;
layout(set = 0, binding = CUBIST_BINDING_MORPH_WEIGHTS) uniform sampler2DArray morphWeightMap;
#endif

layout(location = 0) out vec3 outNormal;
layout(location = 1) flat out uvec4 outRecord;
layout(location = 2) out vec2 outUv;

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
// An array's four texels at the taps (a 1-channel array's as (m, 0, 0), as the CPU fetches
// them), blended with displacement_sampling.h's cubistBlendTaps.
vec3 cubistSampleTaps(sampler2DArray map, CubistTaps taps, int layer, int lod) {
  return cubistBlendTaps(texelFetch(map, ivec3(taps.x0, taps.y0, layer), lod).xyz,
                         texelFetch(map, ivec3(taps.x1, taps.y0, layer), lod).xyz,
                         texelFetch(map, ivec3(taps.x0, taps.y1, layer), lod).xyz,
                         texelFetch(map, ivec3(taps.x1, taps.y1, layer), lod).xyz, taps);
}

// The displacement `sampled` at the taps blended with the morph targets': the same four taps
// in each target's copy of the tile (a slot whose weight is 0 reads a valid layer and adds
// nothing), each target's weight masked by its painted weights where it has them.
vec3 cubistMorphedDisplacement(vec3 sampled, CubistTaps taps, int layer, int lod) {
  int layers = textureSize(displacementMap, 0).z;
  int lastMorphLayer = textureSize(morphMap, 0).z - 1;
  vec3 b[CUBIST_MAX_MORPH_TARGETS];
  vec4 weights = pc.morphWeights;
  bool perTexel = (pc.list.w & CUBIST_PATCH_FLAG_MORPH_WEIGHTS) != 0u;
  vec4 painted = vec4(1.0);
  for (int t = 0; t < CUBIST_MAX_MORPH_TARGETS; ++t) {
    int ml = min(t * layers + layer, lastMorphLayer);
    b[t] = cubistSampleTaps(morphMap, taps, ml, lod);
    // The target's painted weights at the same taps (1 where it has none).
    if (perTexel) painted[t] = cubistSampleTaps(morphWeightMap, taps, ml, lod).x;
  }
  if (perTexel) weights = cubistMaskedMorphWeights(weights, painted);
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
  uint kind = (inRecord.y & 16u) != 0u ? kCubistPatchGregory : kCubistPatchRegular;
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
  cubistEvalPatch(kind, edgeFlags, cp, u, v, position, normal, du, dv);
  shadingNormal = normal;
  if (edge >= 0) {
    s = cubistCanonicalS(edgeFlags, edge, (edge == 0 || edge == 2) ? u : v);
    position = cubistEvalEdge(kind, edgeFlags, cp, edge, s);
  }
  if (kDisplacement) {
    CubistTile tile = tiles[inRecord.x];
    float density = edge >= 0 ? gl_TessLevelOuter[(edge + 1) % 4] : max(gl_TessLevelInner[0], gl_TessLevelInner[1]);
    level = cubistDisplacementLevelForTessLevel(tile, density);
    CubistTaps taps = edge >= 0 ? cubistDisplacementEdgeTaps(tile, edge, s, level) : cubistDisplacementTaps(tile, u, v, level);
    level = taps.level;
    int lod = int(taps.level);
    int layer = int(tile.layer);
    vec3 sampled = cubistSampleTaps(displacementMap, taps, layer, lod);
    precise vec3 d;
    if (pc.morphWeights != vec4(0.0)) {
      d = pc.headlight.w * cubistMorphedDisplacement(sampled, taps, layer, lod);  // morph targets
    } else {
      d = pc.headlight.w * sampled;
    }
    uint mode = (pc.list.w & CUBIST_PATCH_FLAG_NORMAL_MODE) != 0u ? kCubistDisplacementNormal : kCubistDisplacementVector;
    position = cubistApplyDisplacement(mode, position, normal, d);
    if (kVertexNormalMap) {
      vec3 mapped = cubistSampleTaps(normalMap, taps, layer, lod);
      if (dot(mapped, mapped) > 1e-12) shadingNormal = normalize(mapped);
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
