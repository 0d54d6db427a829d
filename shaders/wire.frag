#version 450
#extension GL_GOOGLE_include_directive : require
#include "cubist/shaders/draw_interface.h"

layout(push_constant) uniform Push { DrawConstants draw; };

layout(location = 0) out vec4 outColor;

void main() {
  outColor = draw.wireColor;
}
