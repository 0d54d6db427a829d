#version 450
#extension GL_GOOGLE_include_directive : require
#include "cubist/shaders/draw_interface.h"
#include "cubist/shaders/shading.glsl"

layout(push_constant) uniform Push { DrawConstants draw; };
// The colour mode picks the pipeline (see draw_interface.h).
layout(constant_id = CUBIST_SPEC_BASE_COLOR_MODE) const uint kColorMode = CUBIST_COLOR_SHADED;

layout(location = 0) in vec3 inNormal;
layout(location = 1) flat in uint inPatch;
layout(location = 2) flat in uint inIrregular;

layout(location = 0) out vec4 outColor;

void main() {
  const uint colorMode = kColorMode;
  if (colorMode == CUBIST_COLOR_NORMALS) {
    outColor = vec4(0.5 * normalize(inNormal) + 0.5, 1.0);
    return;
  }
  vec3 albedo = vec3(0.80, 0.78, 0.74);
  if (colorMode == CUBIST_COLOR_PATCHES) albedo = patchColor(inPatch);
  if (colorMode == CUBIST_COLOR_IRREGULAR) albedo = irregularColor(inIrregular);
  if (colorMode == CUBIST_COLOR_PACKED) {
    const vec3 srgb = unpackUnorm4x8(inPatch).rgb;
    albedo = mix(srgb / 12.92, pow((srgb + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), srgb));
  }
  // Linear colour: the sRGB attachment encodes it on store.
  outColor = vec4(shade(albedo, inNormal, draw.headlight.xyz), 1.0);
}
