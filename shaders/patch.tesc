#version 450
// ACC patch pipelines, control stage: passes the control points through (20 per patch; a
// Regular patch's last four are zero, as the CPU evaluator loads them), culls patches that
// cannot be seen (level 0; cubistPatchCulled in patch_interface.h) and sets crack-free
// levels: each outer level comes from its own edge's four boundary control points only, read
// in the edge's canonical direction, and those points are the same floats in both faces of
// the edge, so both faces compute the bit-identical level for it.
#extension GL_GOOGLE_include_directive : require
#define CUBIST_GLSL 1
#include "cubist/engine/patch_eval.h"
#include "cubist/shaders/patch_interface.h"

layout(vertices = 20) out;

layout(push_constant) uniform Push { PatchConstants pc; };
layout(constant_id = CUBIST_SPEC_ODD_SPACING) const bool kOddSpacing = true;

layout(std430, set = 0, binding = CUBIST_BINDING_PATCHES) readonly buffer Patches { PatchRecord records[]; };

layout(location = 0) in vec3 inPoint[];
layout(location = 1) in uint inPatch[];

layout(location = 0) out vec3 outPoint[];
layout(location = 1) patch out uvec4 outRecord;

void main() {
  outPoint[gl_InvocationID] = gl_InvocationID < gl_PatchVerticesIn ? inPoint[gl_InvocationID] : vec3(0.0);
  if (gl_InvocationID != 0) return;

  PatchRecord record = records[inPatch[0]];
  outRecord = uvec4(record.face, record.kindFlags, record.square, record.irregular);
  uint kind = (record.kindFlags & CUBIST_RECORD_GREGORY) != 0u ? kCubistPatchGregory : kCubistPatchRegular;
  uint edgeFlags = record.kindFlags & 15u;
  vec3 cp[20];
  for (int i = 0; i < 20; ++i) cp[i] = i < gl_PatchVerticesIn ? inPoint[i] : vec3(0.0);

  if ((pc.list.w & CUBIST_PATCH_FLAG_CULL) != 0u) {
    vec3 lo = cp[0];
    vec3 hi = cp[0];
    for (int i = 1; i < gl_PatchVerticesIn; ++i) {
      lo = min(lo, cp[i]);
      hi = max(hi, cp[i]);
    }
    if (cubistPatchCulled(pc, record, lo, hi)) {
      gl_TessLevelOuter[0] = 0.0;
      gl_TessLevelOuter[1] = 0.0;
      gl_TessLevelOuter[2] = 0.0;
      gl_TessLevelOuter[3] = 0.0;
      gl_TessLevelInner[0] = 0.0;
      gl_TessLevelInner[1] = 0.0;
      return;
    }
  }

  // patch_eval edge k (0: v = 0, 1: u = 1, 2: v = 1, 3: u = 0) is Vulkan outer level
  // (k + 1) % 4 (outer 0: u = 0, 1: v = 0, 2: u = 1, 3: v = 1).
  float level[4];
  for (int edge = 0; edge < 4; ++edge) {
    vec3 p0;
    vec3 p1;
    vec3 p2;
    vec3 p3;
    cubistEdgeControlPoints(kind, edge, cp, p0, p1, p2, p3);
    level[edge] = cubistEdgeReversed(edgeFlags, edge) ? cubistEdgeLevel(pc.viewProjection, p3, p2, p1, p0, pc.tess)
                                                       : cubistEdgeLevel(pc.viewProjection, p0, p1, p2, p3, pc.tess);
  }
  gl_TessLevelOuter[1] = level[0];
  gl_TessLevelOuter[2] = level[1];
  gl_TessLevelOuter[3] = level[2];
  gl_TessLevelOuter[0] = level[3];
  // Inner 0 subdivides along u (like the v = 0 and v = 1 edges), inner 1 along v.
  bool framed = max(max(level[0], level[1]), max(level[2], level[3])) > 1.0;
  float inner0 = max(level[0], level[2]);
  float inner1 = max(level[1], level[3]);
  gl_TessLevelInner[0] = cubistInnerLevel(inner0, framed, kOddSpacing);
  gl_TessLevelInner[1] = cubistInnerLevel(inner1, framed, kOddSpacing);
}
