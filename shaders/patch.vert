#version 450
// ACC patch pipelines, vertex stage: vertex pulling. Patches are drawn as patch lists of
// unshared, sequential control points (16 for Regular, 20 for Gregory faces), so the patch
// of a control point is gl_VertexIndex / points-per-patch; it goes to the control stage with
// the point, because gl_PrimitiveID cannot be trusted on every driver (lavapipe restarts it
// every 1024 control points).
#extension GL_GOOGLE_include_directive : require
#include "cubist/shaders/patch_interface.h"

layout(push_constant) uniform Push { PatchConstants pc; };

// Three floats a point, packed: a vec3 array would take std430's 16-byte stride.
layout(std430, set = 0, binding = CUBIST_BINDING_POINTS) readonly buffer Points { float points[]; };

layout(location = 0) out vec3 outPoint;
layout(location = 1) out uint outPatch;

void main() {
  uint local = uint(gl_VertexIndex);
  uint at = 3u * (pc.list.x + local);
  outPoint = vec3(points[at], points[at + 1u], points[at + 2u]);
  outPatch = pc.list.y + local / pc.list.z;
}
