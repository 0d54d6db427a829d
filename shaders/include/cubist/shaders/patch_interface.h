// The interface between the runtime's C++ and the ACC patch pipelines (patch.vert,
// patch.tesc, patch.tese, patch.frag), written once in the common subset of C++ and GLSL
// like draw_interface.h: descriptor bindings, colour modes, the push-constant block, the
// per-patch record, and the edge tessellation-level formula that the control stage runs and
// the CPU repeats to size its draw batches.
#ifndef CUBIST_SHADERS_PATCH_INTERFACE_H
#define CUBIST_SHADERS_PATCH_INTERFACE_H

#include "cubist/shaders/glsl_types.h"

#ifdef __cplusplus
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace cubist::gpu {
using glm::clamp;
using glm::length;
using glm::max;
#define CUBIST_PI_FN inline
#define CUBIST_PI_IN(T) const T&
#define CUBIST_PI_PRECISE
#else
#define CUBIST_PI_FN
#define CUBIST_PI_IN(T) in T
#define CUBIST_PI_PRECISE precise
#endif

// Descriptor set 0 of the patch pipelines.
#define CUBIST_BINDING_POINTS 0   // storage buffer: control points as 3 floats, lists back to back
#define CUBIST_BINDING_PATCHES 1  // storage buffer: PatchRecord per drawn patch
#define CUBIST_BINDING_CAPTURE 2  // storage buffer: captured evaluation-stage vertices
#define CUBIST_BINDING_TILES 3    // storage buffer: uint tile geometry word per base face (cubistPackTile)
// Storage buffer of uint: the asset's tile sets (displacement_sampling.h, "Storage") as the
// device holds them. Words 0..CUBIST_TEXEL_SETS-1 give where each set starts (the
// displacement, then the drawn morph targets, then their weights; CUBIST_NO_SET for none); a
// set is one word per face, the absolute index of the face's run, then the runs.
#define CUBIST_BINDING_TEXELS 4
#define CUBIST_MAX_MORPH_TARGETS 4  // blended at once (PatchConstants::morphWeights)
#define CUBIST_TEXEL_SETS 9u        // 1 + 2 * CUBIST_MAX_MORPH_TARGETS
#define CUBIST_TEXEL_SET_DISPLACEMENT 0u
#define CUBIST_TEXEL_SET_MORPH 1u          // + t
#define CUBIST_TEXEL_SET_MORPH_WEIGHTS 5u  // + t
#define CUBIST_NO_SET 0xffffffffu

// PatchConstants::list.w bits 0..7: the colour mode; bit 8: displacement on; bit 9: the
// asset's displacement is scalar along the normal (else a vector); bit 10: a drawn morph
// target has per-texel weights.
// The colour mode and displacement also pick the pipeline: they are specialization
// constants of the evaluation and fragment stages (a shader compiler for a SIMD CPU, as
// lavapipe's, runs both sides of a branch under a mask, so disabled displacement would
// otherwise still cost its fetches on every vertex).
#define CUBIST_SPEC_DISPLACEMENT 0  // patch.tese: bool, displacement on
#define CUBIST_SPEC_COLOR_MODE 2    // patch.frag: uint, the colour mode
#define CUBIST_PATCH_COLOR_SHADED 0u
#define CUBIST_PATCH_COLOR_PATCHES 1u
#define CUBIST_PATCH_COLOR_IRREGULAR 2u
#define CUBIST_PATCH_COLOR_NORMALS 3u
#define CUBIST_PATCH_FLAG_DISPLACEMENT 256u
#define CUBIST_PATCH_FLAG_NORMAL_MODE 512u
#define CUBIST_PATCH_FLAG_MORPH_WEIGHTS 1024u

// The largest level the pipelines ask for (every Vulkan tessellator supports 64).
#define CUBIST_MAX_TESS_LEVEL 64.0f
// The least inner level of a patch with an outer level above 1. A quad whose inner level is
// 1 while an outer one is not gets a "picture frame" anyway (the tessellator raises the inner
// level to just above 1); with fractional-odd spacing that frame's inner ring then lies within
// the fixed-point step of the boundary, i.e. exactly on u or v = 0 or 1, where it is neither
// needed nor wanted. Just above 1 the ring moves off the boundary and nothing else changes.
#define CUBIST_MIN_FRAMED_INNER_LEVEL (1.0f + 1.0f / 256.0f)

// Push constants of every patch pipeline: 128 bytes, the minimum every device offers.
// std430, all members 16-byte aligned, so C++ and GLSL agree on the layout.
struct PatchConstants {
  mat4 viewProjection;
  // x: uniform level (> 0), or 0 for screen-space levels; y: target pixels per segment
  // (screen-space levels); z, w: viewport width and height in pixels.
  vec4 tess;
  vec4 headlight;  // xyz: unit vector towards the light; w: displacement scale
  // x: first control point of the drawn list in the points buffer; y: first PatchRecord
  // of the list; z: control points per patch (16 or 20); w: colour mode | flags.
  uvec4 list;
  // Weights of up to four morph targets (0 for unused slots): the displacement is
  // (1 - sum w) D + sum w_i B_i (cubistMorphBlend); all 0: D alone, as without targets.
  vec4 morphWeights;
};

// One drawn patch (std430: 16 bytes).
struct PatchRecord {
  uint face;        // base face (index into the asset's quads and into AccPatches)
  uint kindFlags;   // bits 0..3: ACC edgeFlags; bit 4: Gregory
  uint square;      // the polycube square the face came from
  uint irregular;   // corners of the face whose valence is not 4 (0..4)
};

// One vertex captured from the evaluation stage (tests): std430, 48 bytes.
struct CapturedVertex {
  uint face;
  int edge;   // patch_eval edge index the vertex lies on exactly, or -1 inside
  float u;
  float v;
  float s;    // the canonical edge parameter used on an edge (else -1)
  float x;    // the output position (displaced when displacement is on)
  float y;
  float z;
  uint level;  // the displacement tile level sampled (0 without displacement)
  float nx;    // the ACC unit normal
  float ny;
  float nz;
};

// A point in pixels from the viewport centre (the caller has checked clip.w > 0).
CUBIST_PI_FN vec2 cubistScreenPoint(CUBIST_PI_IN(mat4) viewProjection, CUBIST_PI_IN(vec3) p,
                                    CUBIST_PI_IN(vec2) halfViewport) {
  CUBIST_PI_PRECISE vec4 clip = viewProjection * vec4(p, 1.0f);
  CUBIST_PI_PRECISE vec2 screen = vec2(clip.x / clip.w, clip.y / clip.w) * halfViewport;
  return screen;
}

// Screen-space length, in pixels, of an edge's control polygon p0..p3 (given in the edge's
// canonical direction, so that both faces of the edge run the identical float expression),
// over the target segment length: the edge's tessellation level, clamped to [1, 64]. With a
// uniform level (tess.x > 0) that level. An edge reaching to or behind the eye plane asks
// for the largest level.
CUBIST_PI_FN float cubistEdgeLevel(CUBIST_PI_IN(mat4) viewProjection, CUBIST_PI_IN(vec3) p0,
                                   CUBIST_PI_IN(vec3) p1, CUBIST_PI_IN(vec3) p2,
                                   CUBIST_PI_IN(vec3) p3, CUBIST_PI_IN(vec4) tess) {
  if (tess.x > 0.0f) return clamp(tess.x, 1.0f, CUBIST_MAX_TESS_LEVEL);
  vec4 w = vec4((viewProjection * vec4(p0, 1.0f)).w, (viewProjection * vec4(p1, 1.0f)).w,
                (viewProjection * vec4(p2, 1.0f)).w, (viewProjection * vec4(p3, 1.0f)).w);
  if (w.x <= 1e-6f || w.y <= 1e-6f || w.z <= 1e-6f || w.w <= 1e-6f) return CUBIST_MAX_TESS_LEVEL;
  vec2 halfViewport = 0.5f * vec2(tess.z, tess.w);
  vec2 s0 = cubistScreenPoint(viewProjection, p0, halfViewport);
  vec2 s1 = cubistScreenPoint(viewProjection, p1, halfViewport);
  vec2 s2 = cubistScreenPoint(viewProjection, p2, halfViewport);
  vec2 s3 = cubistScreenPoint(viewProjection, p3, halfViewport);
  CUBIST_PI_PRECISE float pixels = length(s1 - s0) + length(s2 - s1) + length(s3 - s2);
  return clamp(pixels / max(tess.y, 1e-3f), 1.0f, CUBIST_MAX_TESS_LEVEL);
}

#ifdef __cplusplus
static_assert(sizeof(PatchConstants) == 128, "push-constant layout must match std430");
static_assert(sizeof(PatchRecord) == 16, "PatchRecord mirrors a 16-byte std430 struct");
static_assert(sizeof(CapturedVertex) == 48, "CapturedVertex mirrors a 48-byte std430 struct");
}  // namespace cubist::gpu
#undef CUBIST_PI_FN
#undef CUBIST_PI_IN
#undef CUBIST_PI_PRECISE
#endif

#endif  // CUBIST_SHADERS_PATCH_INTERFACE_H
