#version 450
// Compiles engine/include/cubist/engine/patch_eval.h as GLSL, the way the runtime's
// tessellation evaluation shader uses it: one patch per base face, its record and control
// points from storage buffers.
#extension GL_GOOGLE_include_directive : require

layout(quads, equal_spacing, ccw) in;

#define CUBIST_GLSL 1
#include "cubist/engine/patch_eval.h"

// AccPatch in acc_patches.h.
struct PatchRecord {
  uint kind;
  uint firstFloat;
  uint pointCount;
  uint edgeFlags;
};

layout(std430, set = 0, binding = 0) readonly buffer Records { PatchRecord records[]; };
layout(std430, set = 0, binding = 1) readonly buffer Points { float points[]; };

layout(location = 0) out vec3 outNormal;
layout(location = 1) out vec3 outDu;
layout(location = 2) out vec3 outDv;

void main() {
  PatchRecord record = records[gl_PrimitiveID];
  vec3 cp[20];
  for (uint i = 0u; i < 20u; ++i) {
    uint o = record.firstFloat + 3u * i;
    cp[i] = i < record.pointCount ? vec3(points[o], points[o + 1u], points[o + 2u]) : vec3(0.0f);
  }
  vec3 position;
  vec3 normal;
  vec3 du;
  vec3 dv;
  cubistEvalPatch(record.kind, record.edgeFlags, cp, gl_TessCoord.x, gl_TessCoord.y, position,
                  normal, du, dv);
  gl_Position = vec4(position, 1.0f);
  outNormal = normal;
  outDu = du;
  outDv = dv;
}
