#pragma once
// The heat colourings' legend (view.h, HeatLegend): the fixed scale of heat_scale.h with its
// ticks, the asset's own range, and the legend drawn into a headless image.
#include "cubist/engine/asset.h"
#include "cubist/runtime/view.h"

namespace cubist::runtime {

// Draws the legend along the bottom of `image` (sRGB RGBA8): a dark band, the colour bar of
// the scale and the ticks' labels in a small built-in font.
void drawHeatLegend(RgbaImage& image, const HeatLegend& legend, ColorMode mode);

}  // namespace cubist::runtime
