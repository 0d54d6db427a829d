// The heat maps' fixed colour scales (cubist-view --color angle|area|distance), written once in
// the common subset of C++ and GLSL: the fragment stage colours the surface with them and the
// CPU draws the legend with the same numbers. Fixed, not fitted to an asset, so that pictures
// of different bakes compare (docs/design/heat-maps.md).
//
//  - angle: the angle distortion (s1/s2 + s2/s1) / 2 from 1 (conformal) to 1.5, viridis;
//  - area: log2 of the area ratio from -1 (half the area) to +1 (twice), a diverging map
//    (ColorBrewer RdBu: blue shrunk, white kept, red stretched);
//  - distance: the distance to the input mesh from 0 to 0.005 of its bounding-box diagonal,
//    viridis.
// Values beyond either end take the end's colour.
#ifndef CUBIST_SHADERS_HEAT_SCALE_H
#define CUBIST_SHADERS_HEAT_SCALE_H

#include "cubist/shaders/glsl_types.h"

#ifdef __cplusplus
#include <glm/common.hpp>
namespace cubist::gpu {
using glm::clamp;
using glm::min;
#define CUBIST_HS_FN inline
#else
#define CUBIST_HS_FN
#endif

#define CUBIST_HEAT_ANGLE_LOW 1.0f
#define CUBIST_HEAT_ANGLE_HIGH 1.5f
#define CUBIST_HEAT_AREA_LOW -1.0f
#define CUBIST_HEAT_AREA_HIGH 1.0f
#define CUBIST_HEAT_DISTANCE_LOW 0.0f
#define CUBIST_HEAT_DISTANCE_HIGH 0.005f
#define CUBIST_HEAT_STOPS 9

// The stops in sRGB, 0..255, evenly spaced over the scale.
// matplotlib's viridis at 0, 1/8, ..., 1.
CUBIST_HS_FN vec3 cubistViridisStop(int k) {
  const vec3 stops[CUBIST_HEAT_STOPS] = {vec3(68.0f, 1.0f, 84.0f),    vec3(71.0f, 44.0f, 122.0f),
                                         vec3(59.0f, 81.0f, 139.0f),  vec3(44.0f, 113.0f, 142.0f),
                                         vec3(33.0f, 144.0f, 141.0f), vec3(39.0f, 173.0f, 129.0f),
                                         vec3(92.0f, 200.0f, 99.0f),  vec3(170.0f, 220.0f, 50.0f),
                                         vec3(253.0f, 231.0f, 37.0f)};
  return stops[k];
}
// ColorBrewer's 9-class RdBu, blue (low) to red (high).
CUBIST_HS_FN vec3 cubistDivergingStop(int k) {
  const vec3 stops[CUBIST_HEAT_STOPS] = {vec3(33.0f, 102.0f, 172.0f),  vec3(67.0f, 147.0f, 195.0f),
                                         vec3(146.0f, 197.0f, 222.0f), vec3(209.0f, 229.0f, 240.0f),
                                         vec3(247.0f, 247.0f, 247.0f), vec3(253.0f, 219.0f, 199.0f),
                                         vec3(244.0f, 165.0f, 130.0f), vec3(214.0f, 96.0f, 77.0f),
                                         vec3(178.0f, 24.0f, 43.0f)};
  return stops[k];
}

// sRGB colour (0..1) of t in [0, 1] on the scale: linear between the stops.
CUBIST_HS_FN vec3 cubistHeatColor(bool diverging, float t) {
  float x = clamp(t, 0.0f, 1.0f) * float(CUBIST_HEAT_STOPS - 1);
  int k = min(int(x), CUBIST_HEAT_STOPS - 2);
  float f = x - float(k);
  vec3 a = diverging ? cubistDivergingStop(k) : cubistViridisStop(k);
  vec3 b = diverging ? cubistDivergingStop(k + 1) : cubistViridisStop(k + 1);
  return (a + (b - a) * f) * (1.0f / 255.0f);
}

// measure: 0 angle, 1 area, 2 distance (HeatMeasure); t of a value on its scale.
CUBIST_HS_FN float cubistHeatLow(uint measure) {
  return measure == 0u ? CUBIST_HEAT_ANGLE_LOW : measure == 1u ? CUBIST_HEAT_AREA_LOW : CUBIST_HEAT_DISTANCE_LOW;
}
CUBIST_HS_FN float cubistHeatHigh(uint measure) {
  return measure == 0u ? CUBIST_HEAT_ANGLE_HIGH : measure == 1u ? CUBIST_HEAT_AREA_HIGH : CUBIST_HEAT_DISTANCE_HIGH;
}
CUBIST_HS_FN vec3 cubistHeatValueColor(uint measure, float value) {
  float t = (value - cubistHeatLow(measure)) / (cubistHeatHigh(measure) - cubistHeatLow(measure));
  return cubistHeatColor(measure == 1u, t);
}

#undef CUBIST_HS_FN
#ifdef __cplusplus
}  // namespace cubist::gpu
#endif

#endif  // CUBIST_SHADERS_HEAT_SCALE_H
