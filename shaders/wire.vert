#version 450
// Wireframe overlay: a line list of the quad edges (no triangle diagonals). The surface
// pass is depth-biased away from the camera, so these lines win the depth test where they
// lie on visible faces and stay hidden behind nearer ones.
#extension GL_GOOGLE_include_directive : require
#include "cubist/shaders/draw_interface.h"

layout(push_constant) uniform Push { DrawConstants draw; };

layout(location = CUBIST_ATTRIB_POSITION) in vec3 inPosition;

void main() {
  gl_Position = draw.viewProjection * vec4(inPosition, 1.0);
}
