#version 450
// Compiles engine/include/cubist/engine/displacement_sampling.h (with patch_eval.h) as GLSL,
// the way the runtime's tessellation evaluation shader uses them: per base face an ACC patch
// record, its control points and its displacement tile record from storage buffers, and the
// displacement array sampled with texelFetch.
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
layout(std430, set = 0, binding = 2) readonly buffer Tiles { CubistTile tiles[]; };
layout(set = 0, binding = 3) uniform sampler2DArray displacementArray;
layout(push_constant) uniform Push { uint mode; float tessLevel; } push;

layout(location = 0) out vec3 outNormal;

vec3 fetchTap(uint layer, uint level, uint x, uint y) {
  return texelFetch(displacementArray, ivec3(int(x), int(y), int(layer)), int(level)).xyz;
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
  CubistTile tile = tiles[gl_PrimitiveID];
  uint level = cubistDisplacementLevelForTessLevel(tile, push.tessLevel);
  CubistTaps taps = cubistDisplacementTaps(tile, u, v, level);
  vec3 d = cubistBlendTaps(fetchTap(tile.layer, taps.level, taps.x0, taps.y0),
                           fetchTap(tile.layer, taps.level, taps.x1, taps.y0),
                           fetchTap(tile.layer, taps.level, taps.x0, taps.y1),
                           fetchTap(tile.layer, taps.level, taps.x1, taps.y1), taps);
  CubistTaps edgeTaps = cubistDisplacementEdgeTaps(tile, 1, 0.25, level);
  d += 0.0 * vec3(edgeTaps.fx);
  float h = cubistBlendTapsScalar(d.x, d.y, d.z, d.x, taps);
  vec3 q = cubistApplyDisplacement(push.mode, p, n, d) + cubistApplyNormalDisplacement(p, n, h);
  outNormal = n;
  gl_Position = vec4(q, 1.0);
}
