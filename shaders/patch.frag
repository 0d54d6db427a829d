#version 450
// ACC patch pipelines, fragment stage: shaded, or coloured by polycube square, by the face's
// number of extraordinary corners (the paper's Fig. 12a), by the normal, by a heat map, or by the
// asset's paint (per pixel from its texels, paint_sampling.h). The shading
// normal is the evaluation stage's, interpolated: the displaced surface's own normal with
// displacement on, else the ACC normal.
#extension GL_GOOGLE_include_directive : require
#define CUBIST_GLSL 1
#include "cubist/shaders/patch_interface.h"
#include "cubist/shaders/shading.glsl"
#include "cubist/shaders/heat_scale.h"
#include "cubist/engine/paint_sampling.h"

layout(push_constant) uniform Push { PatchConstants pc; };
layout(constant_id = CUBIST_SPEC_COLOR_MODE) const uint kColorMode = CUBIST_PATCH_COLOR_SHADED;

layout(location = 0) in vec3 inNormal;
layout(location = 1) flat in uvec4 inRecord;  // face, kind and edge flags, square, irregular corners
layout(location = 2) in vec2 inUv;
layout(location = 3) in float inHeat;

layout(location = 0) out vec4 outColor;

layout(std430, set = 0, binding = CUBIST_BINDING_TEXELS) readonly buffer Texels { uint texels[]; };

vec3 srgbToLinear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c)); }

// The face's paint at (u, v), premultiplied (rgb * a, a), sRGB colour; 0 where it has none. The
// bilinear blend of the cell's four texels with the same weights as the CPU's samplePaint, so a
// point on a base-face edge reads the same two shared texels from either face.
vec4 paintAt(uint face, vec2 uv) {
  uint set = texels[CUBIST_TEXEL_SET_PAINT];
  if (set == CUBIST_NO_SET) return vec4(0.0);
  uint r = texels[set];
  uint start = texels[set + 1u + face];
  if (start == CUBIST_NO_SET) return vec4(0.0);
  CubistPaintAxis x = cubistPaintAxis(uv.x, r);
  CubistPaintAxis y = cubistPaintAxis(uv.y, r);
  uint at = start + cubistPaintTexelIndex(r, x.k, y.k);
  return cubistBlendPaint(cubistPremultipliedPaint(texels[at]), cubistPremultipliedPaint(texels[at + 1u]),
                          cubistPremultipliedPaint(texels[at + r + 1u]), cubistPremultipliedPaint(texels[at + r + 2u]),
                          x.f, y.f);
}

void main() {
  const uint mode = kColorMode;
  vec3 n = normalize(inNormal);
  if (mode == CUBIST_PATCH_COLOR_NORMALS) {
    outColor = vec4(0.5 * n + 0.5, 1.0);
    return;
  }
  vec3 albedo = vec3(0.80, 0.78, 0.74);
  if (mode == CUBIST_PATCH_COLOR_PATCHES) albedo = patchColor(inRecord.z);
  if (mode == CUBIST_PATCH_COLOR_IRREGULAR) albedo = irregularColor(inRecord.w);
  if (mode >= CUBIST_PATCH_COLOR_ANGLE && mode <= CUBIST_PATCH_COLOR_DISTANCE) {
    // The scale's colour (sRGB, so decoded for the sRGB attachment), lit only softly so the
    // colour stays readable against the legend.
    vec3 c = cubistHeatValueColor(mode - CUBIST_PATCH_COLOR_ANGLE, inHeat);
    vec3 lin = mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
    outColor = vec4(lin * (0.55 + 0.45 * max(dot(n, pc.headlight.xyz), 0.0)), 1.0);
    return;
  }
  if (mode == CUBIST_PATCH_COLOR_PAINT) {
    vec4 p = paintAt(inRecord.x, inUv);
    if (p.a > 0.0) albedo = mix(albedo, srgbToLinear(p.rgb / p.a), p.a);
  }
  // Linear colour: the sRGB attachment encodes it on store.
  outColor = vec4(shade(albedo, n, pc.headlight.xyz), 1.0);
}
