#version 450
// ACC patch pipelines, fragment stage: shaded, or coloured by polycube square, by the face's
// number of extraordinary corners (the paper's Fig. 12a), or by the normal. With
// displacement on, the shading normal comes from the asset's normal-map tile of the face
// (displacement_sampling.h's taps and blend, per pixel, at the tile level whose texels are
// about a pixel apart); otherwise it is the interpolated ACC normal.
#extension GL_GOOGLE_include_directive : require
#define CUBIST_GLSL 1
#include "cubist/engine/displacement_sampling.h"
#include "cubist/shaders/patch_interface.h"
#include "cubist/shaders/shading.glsl"

layout(std430, set = 0, binding = CUBIST_BINDING_TILES) readonly buffer Tiles { CubistTile tiles[]; };
layout(set = 0, binding = CUBIST_BINDING_NORMALS) uniform sampler2DArray normalMap;

layout(push_constant) uniform Push { PatchConstants pc; };
layout(constant_id = CUBIST_SPEC_NORMAL_MAP) const bool kNormalMap = false;
layout(constant_id = CUBIST_SPEC_COLOR_MODE) const uint kColorMode = CUBIST_PATCH_COLOR_SHADED;

layout(location = 0) in vec3 inNormal;
layout(location = 1) flat in uvec4 inRecord;  // face, kind and edge flags, square, irregular corners
layout(location = 2) in vec2 inUv;

layout(location = 0) out vec4 outColor;

void main() {
  const uint mode = kColorMode;
  vec3 n = normalize(inNormal);
  if (kNormalMap) {
    CubistTile tile = tiles[inRecord.x];
    vec2 footprint = fwidth(inUv) * float(tile.size);
    float texelsPerPixel = max(max(footprint.x, footprint.y), 1.0);
    uint level = min(uint(log2(texelsPerPixel)), tile.levels - 1u);
    // The tile's bilinear taps (displacement_sampling.h's addressing, cubistTileAxis), without
    // cubistDisplacementTaps' exact edge path: a shading normal needs no bit-identical edges,
    // and this stage runs for every pixel.
    uint ox;
    uint oy;
    cubistTileOrigin(tile, level, ox, oy);
    uint r = cubistTileResolution(tile.size, level);
    uint i0;
    uint i1;
    uint j0;
    uint j1;
    float fx;
    float fy;
    cubistTileAxis(inUv.x, r, false, i0, i1, fx);
    cubistTileAxis(inUv.y, r, false, j0, j1, fy);
    int lod = int(level);
    int layer = int(tile.layer);
    vec3 t00 = texelFetch(normalMap, ivec3(ox + i0, oy + j0, layer), lod).xyz;
    vec3 t10 = texelFetch(normalMap, ivec3(ox + i1, oy + j0, layer), lod).xyz;
    vec3 t01 = texelFetch(normalMap, ivec3(ox + i0, oy + j1, layer), lod).xyz;
    vec3 t11 = texelFetch(normalMap, ivec3(ox + i1, oy + j1, layer), lod).xyz;
    vec3 mapped = mix(mix(t00, t10, fx), mix(t01, t11, fx), fy);
    if (dot(mapped, mapped) > 1e-12) n = normalize(mapped);
  }
  if (mode == CUBIST_PATCH_COLOR_NORMALS) {
    outColor = vec4(0.5 * n + 0.5, 1.0);
    return;
  }
  vec3 albedo = vec3(0.80, 0.78, 0.74);
  if (mode == CUBIST_PATCH_COLOR_PATCHES) albedo = patchColor(inRecord.z);
  if (mode == CUBIST_PATCH_COLOR_IRREGULAR) albedo = irregularColor(inRecord.w);
  // Linear colour: the sRGB attachment encodes it on store.
  outColor = vec4(shade(albedo, n, pc.headlight.xyz), 1.0);
}
