#version 450
// Compiles engine/include/cubist/engine/displacement_sampling.h (with patch_eval.h) as GLSL,
// the way the runtime's tessellation evaluation shader uses them: per base face an ACC patch
// record, its control points, its tile word and the quantised texels from storage buffers,
// decoded and blended in the shader.
#extension GL_GOOGLE_include_directive : require

layout(quads, equal_spacing, ccw) in;

#define CUBIST_GLSL 1
#include "cubist/engine/patch_eval.h"
#include "cubist/engine/displacement_sampling.h"

struct PatchRecord {
  uint kind;
  uint firstFloat;
  uint pointCount;
  uint edgeFlags;
};

layout(std430, set = 0, binding = 0) readonly buffer Records { PatchRecord records[]; };
layout(std430, set = 0, binding = 1) readonly buffer Points { float points[]; };
layout(std430, set = 0, binding = 2) readonly buffer Tiles { uint tileWords[]; };
layout(std430, set = 0, binding = 3) readonly buffer Texels { uint texels[]; };
layout(push_constant) uniform Push { uint mode; float tessLevel; } push;

layout(location = 0) out vec3 outNormal;

// A texel of the run at `run`, decoded as the runtime's evaluation stage does.
vec3 fetchTap(uint run, CubistTile tile, uint level, uint i, uint j) {
  uint header = texels[run];
  uint bits = cubistTileValueBits(header);
  vec3 value = vec3(0.0);
  for (uint c = 0u; c < 3u; ++c) {
    uint word;
    uint shift;
    cubistTexelAddress(tile.size, 3u, bits, level, i, j, c, word, shift);
    uint q = (texels[run + 4u + word] >> shift) & ((1u << bits) - 1u);
    value[c] = cubistDecodeTexel(uintBitsToFloat(texels[run + 1u + c]), cubistTileExponent(header), q);
  }
  return value;
}

void main() {
  PatchRecord record = records[gl_PrimitiveID];
  vec3 cp[20];
  for (uint i = 0u; i < 20u; ++i) {
    uint base = record.firstFloat + 3u * i;
    cp[i] = i < record.pointCount ? vec3(points[base], points[base + 1u], points[base + 2u])
                                  : vec3(0.0);
  }
  vec3 p;
  vec3 n;
  vec3 du;
  vec3 dv;
  float u = gl_TessCoord.x;
  float v = gl_TessCoord.y;
  cubistEvalPatch(record.kind, record.edgeFlags, cp, u, v, p, n, du, dv);
  CubistTile tile = cubistUnpackTile(tileWords[gl_PrimitiveID]);
  uint run = texels[gl_PrimitiveID];
  CubistTaps taps = cubistDisplacementTaps(tile, u, v, push.tessLevel);
  vec3 t00 = fetchTap(run, tile, taps.level, taps.i0, taps.j0);
  vec3 t10 = fetchTap(run, tile, taps.level, taps.i1, taps.j0);
  vec3 t01 = fetchTap(run, tile, taps.level, taps.i0, taps.j1);
  vec3 t11 = fetchTap(run, tile, taps.level, taps.i1, taps.j1);
  vec3 d = cubistBlendTaps(t00, t10, t01, t11, taps);
  CubistTaps edgeTaps = cubistDisplacementEdgeTaps(tile, 1, 0.25, push.tessLevel);
  d += 0.0 * vec3(edgeTaps.fx);
  float h = cubistBlendTapsScalar(d.x, d.y, d.z, d.x, taps);
  vec3 gu;
  vec3 gv;
  cubistBlendTapsGradient(t00, t10, t01, t11, cubistCellTaps(tile, u, v, push.tessLevel), gu, gv);
  vec3 q = cubistApplyDisplacement(push.mode, p, n, d) + cubistApplyNormalDisplacement(p, n, h);
  outNormal = cubistDisplacedNormal(push.mode, du, dv, n, gu, gv);
  gl_Position = vec4(q, 1.0);
}
