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

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace cubist::gpu {
using glm::abs;
using glm::clamp;
using glm::cross;
using glm::dot;
using glm::length;
using glm::max;
using glm::min;
#define CUBIST_PI_FN inline
#define CUBIST_PI_IN(T) const T&
#define CUBIST_PI_OUT(T) T&
#define CUBIST_PI_PRECISE
#else
#define CUBIST_PI_FN
#define CUBIST_PI_IN(T) in T
#define CUBIST_PI_OUT(T) out T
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
// set is one word per face, the absolute index of the face's run, then the runs. The heat
// maps (angle, area, distance: HeatMeasure order) follow where the view draws them, and the
// paint last: its resolution R, per face the absolute index of its (R + 1)^2 RGBA8 words (or
// CUBIST_NO_SET), then the words (paint_sampling.h).
#define CUBIST_BINDING_TEXELS 4
#define CUBIST_MAX_MORPH_TARGETS 4  // blended at once (PatchConstants::morphWeights)
#define CUBIST_TEXEL_SETS 13u       // 1 + 2 * CUBIST_MAX_MORPH_TARGETS + 3 + 1
#define CUBIST_TEXEL_SET_DISPLACEMENT 0u
#define CUBIST_TEXEL_SET_MORPH 1u          // + t
#define CUBIST_TEXEL_SET_MORPH_WEIGHTS 5u  // + t
#define CUBIST_TEXEL_SET_HEAT 9u           // + measure
#define CUBIST_TEXEL_SET_PAINT 12u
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
#define CUBIST_SPEC_GREGORY 3       // patch.tese: bool, the list's patches are Gregory patches
#define CUBIST_SPEC_ODD_SPACING 4   // patch.tesc: bool, fractional-odd spacing (else equal)
#define CUBIST_PATCH_COLOR_SHADED 0u
#define CUBIST_PATCH_COLOR_PATCHES 1u
#define CUBIST_PATCH_COLOR_IRREGULAR 2u
#define CUBIST_PATCH_COLOR_NORMALS 3u
// The heat maps (heat_scale.h): the evaluation stage samples the measure's set with the
// displacement's taps and hands the value to the fragment stage, which colours it.
#define CUBIST_PATCH_COLOR_ANGLE 4u
#define CUBIST_PATCH_COLOR_AREA 5u
#define CUBIST_PATCH_COLOR_DISTANCE 6u
// The asset's paint (fragment stage, per pixel from the paint texels) over the shaded albedo.
#define CUBIST_PATCH_COLOR_PAINT 7u
#define CUBIST_PATCH_FLAG_DISPLACEMENT 256u
#define CUBIST_PATCH_FLAG_NORMAL_MODE 512u
#define CUBIST_PATCH_FLAG_MORPH_WEIGHTS 1024u
// Culling on: a patch whose bounds lie wholly outside the view frustum, or whose triangles
// all face away from the eye, gets level 0 (the tessellator discards it).
#define CUBIST_PATCH_FLAG_CULL 2048u

// The largest level the pipelines ask for (every Vulkan tessellator supports 64).
#define CUBIST_MAX_TESS_LEVEL 64.0f
// The control stage's inner level from the larger of the two edges across it, where `framed`
// says an outer level is above 1. With fractional-odd spacing every level in (1, 3] makes 3
// segments, and below 3 two of them are slivers (within a fixed-point step of the boundary
// when the level is just above 1, as the tessellator makes it for a quad whose inner level is
// 1 while an outer one is not). Slivers that thin can round to the wrong orientation on
// screen, so that a patch facing away shows a pixel on its silhouette (and culling it changes
// the image). So a framed inner level is at least 3 there: the same 3 segments, evenly spaced.
// With equal spacing (tests and benchmarks) the least framed level, 2, has no slivers.
CUBIST_PI_FN float cubistInnerLevel(float acrossLevel, bool framed, bool oddSpacing) {
  if (!framed) return acrossLevel;
  return oddSpacing ? max(acrossLevel, 3.0f) : max(acrossLevel, 2.0f);
}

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

// One drawn patch (std430: 80 bytes): the face, and its bounds for culling (the asset's
// AssetPatchBounds; bit 5 of kindFlags says whether the asset has them).
struct PatchRecord {
  uint face;        // base face (index into the asset's quads and into AccPatches)
  uint kindFlags;   // bits 0..3: ACC edgeFlags; bit 4: Gregory; bit 5: bounds known
  uint square;      // the polycube square the face came from
  uint irregular;   // corners of the face whose valence is not 4 (0..4)
  vec4 displacementMin;  // xyz: the displacement box at scale 1 (w unused)
  vec4 displacementMax;
  vec4 bareCone;       // xyz: unit axis, w: sine of the half angle (>= 1: none)
  vec4 displacedCone;  // the same for the displaced surface at scale 1
};
#define CUBIST_RECORD_GREGORY 16u
#define CUBIST_RECORD_BOUNDS 32u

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

// ---- Culling (the control stage decides; the CPU repeats it for batching and statistics) ----

// The eye: the point the projection sends to clip x = y = w = 0 (rows 0, 1 and 3 of the
// matrix), by Cramer's rule. `valid` is false for a projection without one (orthographic).
CUBIST_PI_FN vec3 cubistEyePosition(CUBIST_PI_IN(mat4) m, CUBIST_PI_OUT(bool) valid) {
  vec3 r0 = vec3(m[0][0], m[1][0], m[2][0]);
  vec3 r1 = vec3(m[0][1], m[1][1], m[2][1]);
  vec3 r3 = vec3(m[0][3], m[1][3], m[2][3]);
  vec3 c12 = cross(r1, r3);
  float det = dot(r0, c12);
  valid = abs(det) > 1e-20f;
  if (!valid) return vec3(0.0f);
  return -(m[3][0] * c12 + m[3][1] * cross(r3, r0) + m[3][3] * cross(r0, r1)) / det;
}

// Whether the box [lo, hi] lies wholly on the outer side of one clip plane (x = -w, x = w,
// y = -w, y = w, z = 0, z = w): its corners' outcodes have a bit in common. Linear in homogeneous
// coordinates, so it holds for corners behind the eye too.
CUBIST_PI_FN bool cubistBoxOutsideFrustum(CUBIST_PI_IN(mat4) viewProjection, CUBIST_PI_IN(vec3) lo,
                                          CUBIST_PI_IN(vec3) hi) {
  uint outside = 63u;
  for (int k = 0; k < 8; ++k) {
    vec3 p = vec3((k & 1) != 0 ? hi.x : lo.x, (k & 2) != 0 ? hi.y : lo.y, (k & 4) != 0 ? hi.z : lo.z);
    vec4 c = viewProjection * vec4(p, 1.0f);
    uint code = 0u;
    if (c.x < -c.w) code |= 1u;
    if (c.x > c.w) code |= 2u;
    if (c.y < -c.w) code |= 4u;
    if (c.y > c.w) code |= 8u;
    if (c.z < 0.0f) code |= 16u;
    if (c.z > c.w) code |= 32u;
    outside &= code;
  }
  return outside != 0u;
}

// Whether every triangle with a normal in `cone` (axis, sine of the half angle) and its
// points in the box [lo, hi] faces away from `eye`: (x - eye) . n > 0 for every such point x
// and normal n, that is (x - eye) . axis > sin |x - eye|. The left side minus the right is
// concave in x, so its least value over the box is at a corner: the eight corners decide.
CUBIST_PI_FN bool cubistFacesAway(CUBIST_PI_IN(vec3) eye, CUBIST_PI_IN(vec3) lo, CUBIST_PI_IN(vec3) hi,
                                  CUBIST_PI_IN(vec4) cone) {
  if (cone.w >= 1.0f) return false;
  vec3 axis = vec3(cone.x, cone.y, cone.z);
  for (int k = 0; k < 8; ++k) {
    vec3 d = vec3((k & 1) != 0 ? hi.x : lo.x, (k & 2) != 0 ? hi.y : lo.y, (k & 4) != 0 ? hi.z : lo.z) - eye;
    if (!(dot(d, axis) > cone.w * length(d))) return false;
  }
  return true;
}

// The control stage's decision for one patch: its control points' box (the patch lies in
// their convex hull, Regular and Gregory alike) widened by the displacement's box at scale S,
// against the frustum; and the cone that matches what is drawn (the bare surface without
// displacement or at S = 0, the displaced one at S = 1, none otherwise) against the eye.
CUBIST_PI_FN bool cubistPatchCulled(CUBIST_PI_IN(PatchConstants) pc, CUBIST_PI_IN(PatchRecord) record,
                                    CUBIST_PI_IN(vec3) pointsLo, CUBIST_PI_IN(vec3) pointsHi) {
  if ((pc.list.w & CUBIST_PATCH_FLAG_CULL) == 0u || (record.kindFlags & CUBIST_RECORD_BOUNDS) == 0u) return false;
  bool displaced = (pc.list.w & CUBIST_PATCH_FLAG_DISPLACEMENT) != 0u && pc.headlight.w != 0.0f;
  float scale = displaced ? pc.headlight.w : 0.0f;
  vec3 a = scale * vec3(record.displacementMin.x, record.displacementMin.y, record.displacementMin.z);
  vec3 b = scale * vec3(record.displacementMax.x, record.displacementMax.y, record.displacementMax.z);
  vec3 lo = pointsLo + min(a, b);
  vec3 hi = pointsHi + max(a, b);
  if (cubistBoxOutsideFrustum(pc.viewProjection, lo, hi)) return true;
  bool valid;
  vec3 eye = cubistEyePosition(pc.viewProjection, valid);
  if (!valid) return false;
  if (!displaced) return cubistFacesAway(eye, lo, hi, record.bareCone);
  if (scale == 1.0f) return cubistFacesAway(eye, lo, hi, record.displacedCone);
  return false;
}

#ifdef __cplusplus
static_assert(sizeof(PatchConstants) == 128, "push-constant layout must match std430");
static_assert(sizeof(PatchRecord) == 80, "PatchRecord mirrors an 80-byte std430 struct");
static_assert(sizeof(CapturedVertex) == 48, "CapturedVertex mirrors a 48-byte std430 struct");
}  // namespace cubist::gpu
#undef CUBIST_PI_FN
#undef CUBIST_PI_IN
#undef CUBIST_PI_OUT
#undef CUBIST_PI_PRECISE
#endif

#endif  // CUBIST_SHADERS_PATCH_INTERFACE_H
