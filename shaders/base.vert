#version 450
// Surface pass: the base quads as triangles, with a flat per-quad normal and patch id.
#extension GL_GOOGLE_include_directive : require
#include "cubist/shaders/draw_interface.h"

layout(push_constant) uniform Push { DrawConstants draw; };

layout(location = CUBIST_ATTRIB_POSITION) in vec3 inPosition;
layout(location = CUBIST_ATTRIB_NORMAL) in vec3 inNormal;
layout(location = CUBIST_ATTRIB_PATCH) in uint inPatch;

layout(location = 0) out vec3 outNormal;
layout(location = 1) flat out uint outPatch;

void main() {
  outNormal = inNormal;
  outPatch = inPatch;
  gl_Position = draw.viewProjection * vec4(inPosition, 1.0);
}
