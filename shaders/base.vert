#version 450
// Surface pass: the base quads as triangles, with a flat per-quad normal, patch id and
// number of extraordinary corners.
#extension GL_GOOGLE_include_directive : require
#include "cubist/shaders/draw_interface.h"

layout(push_constant) uniform Push { DrawConstants draw; };

layout(location = CUBIST_ATTRIB_POSITION) in vec3 inPosition;
layout(location = CUBIST_ATTRIB_NORMAL) in vec3 inNormal;
layout(location = CUBIST_ATTRIB_PATCH) in uint inPatch;
layout(location = CUBIST_ATTRIB_IRREGULAR) in uint inIrregular;

layout(location = 0) out vec3 outNormal;
layout(location = 1) flat out uint outPatch;
layout(location = 2) flat out uint outIrregular;

void main() {
  outNormal = inNormal;
  outPatch = inPatch;
  outIrregular = inIrregular;
  gl_Position = draw.viewProjection * vec4(inPosition, 1.0);
}
