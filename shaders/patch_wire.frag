#version 450
// ACC patch pipelines, wireframe pass (polygon mode LINE over the tessellated surface): one
// dark colour. The filled pass is depth-biased away from the camera, so these lines win.
layout(location = 0) in vec3 inNormal;        // unused: declared so that the evaluation
layout(location = 1) flat in uvec4 inRecord;  // stage's outputs all have a consumer
layout(location = 2) in vec2 inUv;
layout(location = 3) in float inHeat;

layout(location = 0) out vec4 outColor;

void main() {
  outColor = vec4(0.02, 0.02, 0.025, 1.0);
}
