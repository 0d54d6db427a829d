// The heat colourings' legend (heat_legend.h).
#include "heat_legend.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <vector>

#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"
#include "cubist/shaders/heat_scale.h"

namespace cubist::runtime {
namespace {

HeatMeasure measureOf(ColorMode mode) {
  switch (mode) {
    case ColorMode::Angle: return HeatMeasure::Angle;
    case ColorMode::Area: return HeatMeasure::Area;
    default: return HeatMeasure::Distance;
  }
}

// A legend value as the scale's coordinate: area ratios on the log2 axis the map is stored on.
double scaleCoordinate(HeatMeasure measure, double value) {
  return measure == HeatMeasure::Area ? std::log2(value) : value;
}

// A tick's number with `decimals` digits after the point, then `suffix`.
std::string label(int decimals, double value, const char* suffix) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f%s", decimals, value, suffix);
  return text;
}

// 5 x 7 glyphs, one row per byte (bit 4 the leftmost pixel).
struct Glyph {
  char c;
  std::array<uint8_t, 7> rows;
};
constexpr Glyph kFont[] = {
    {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}, {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
    {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}}, {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}},
    {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}, {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
    {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}, {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}}, {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}}, {'x', {0x00, 0x00, 0x11, 0x0a, 0x04, 0x0a, 0x11}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}}, {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}},
};
constexpr int kPixel = 2;                  // each font pixel as 2 x 2 image pixels
constexpr int kAdvance = 6 * kPixel;       // a glyph and its gap
constexpr int kTextHeight = 7 * kPixel;

void setPixel(RgbaImage& image, int x, int y, const std::array<uint8_t, 3>& rgb, float alpha = 1.0f) {
  if (x < 0 || y < 0 || x >= int(image.width) || y >= int(image.height)) return;
  uint8_t* p = image.pixels.data() + (std::size_t(y) * image.width + std::size_t(x)) * 4;
  for (int c = 0; c < 3; ++c) p[c] = uint8_t(std::lround(alpha * rgb[std::size_t(c)] + (1.0f - alpha) * p[c]));
  p[3] = 255;
}

void drawText(RgbaImage& image, int x, int y, const std::string& text) {
  for (const char ch : text) {
    const auto* glyph = std::find_if(std::begin(kFont), std::end(kFont), [&](const Glyph& g) { return g.c == ch; });
    if (glyph != std::end(kFont))
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (glyph->rows[std::size_t(row)] & (0x10 >> col))
            for (int dy = 0; dy < kPixel; ++dy)
              for (int dx = 0; dx < kPixel; ++dx) setPixel(image, x + col * kPixel + dx, y + row * kPixel + dy, {235, 235, 235});
    x += kAdvance;
  }
}

}  // namespace

HeatLegend heatLegend(const Asset& asset, ColorMode mode) {
  CUBIST_ASSERT(isHeatColor(mode), "a heat colouring");
  if (!asset.heatMaps)
    throw InputError("the asset has no heat maps (it was baked before them); bake it again to colour it by angle, "
                     "area or distance");
  const HeatMeasure measure = measureOf(mode);
  const uint32_t m = static_cast<uint32_t>(measure);
  HeatLegend legend;
  legend.measure = heatMeasureName(measure);
  const double low = gpu::cubistHeatLow(m), high = gpu::cubistHeatHigh(m);
  // Area's scale is of log2 ratios: its ticks are even in the log, labelled 0.5x 0.71x 1x 1.41x 2x.
  const bool area = measure == HeatMeasure::Area;
  legend.scale = area ? "RdBu" : "viridis";
  legend.quantity = measure == HeatMeasure::Angle ? "angle distortion (s1/s2 + s2/s1) / 2"
                    : area ? "area ratio (below 1 shrunk, above 1 stretched)"
                           : "distance to the input mesh, of its bounding-box diagonal";
  legend.low = area ? std::exp2(low) : low;
  legend.high = area ? std::exp2(high) : high;
  const int intervals = area ? 4 : 5;
  for (int k = 0; k <= intervals; ++k) {
    const double t = low + (high - low) * k / double(intervals);
    if (area) legend.ticks.push_back({std::exp2(t), label(k == 0 ? 1 : k % 2 == 0 ? 0 : 2, std::exp2(t), "x")});
    else if (measure == HeatMeasure::Angle) legend.ticks.push_back({t, label(1, t, "")});
    else legend.ticks.push_back({t, k == 0 ? std::string("0%") : label(1, 100.0 * t, "%")});
  }
  // The asset's range over every face's level-0 texels.
  const AssetTileSet& set = asset.heatMaps->set(measure);
  double lowest = std::numeric_limits<double>::infinity(), largest = -std::numeric_limits<double>::infinity();
  for (uint32_t f = 0; f < asset.displacement->tiles.size(); ++f) {
    const displacement_sampling::CubistTile tile = asset.displacement->tile(f);
    for (uint32_t j = 0; j <= tile.size; ++j)
      for (uint32_t i = 0; i <= tile.size; ++i) {
        const double v = tileValue(set, tile, f, 0, i, j, 0);
        lowest = std::min(lowest, v);
        largest = std::max(largest, v);
      }
  }
  legend.assetLowest = measure == HeatMeasure::Area ? std::exp2(lowest) : lowest;
  legend.assetLargest = measure == HeatMeasure::Area ? std::exp2(largest) : largest;
  return legend;
}

void HeatLegend::writeJson(std::ostream& out) const {
  out << "{\"measure\": \"" << measure << "\", \"scale\": \"" << scale << "\", \"quantity\": \"" << quantity
      << "\", \"low\": " << low << ", \"high\": " << high << ", \"ticks\": [";
  for (std::size_t k = 0; k < ticks.size(); ++k)
    out << (k ? ", " : "") << "{\"value\": " << ticks[k].value << ", \"label\": \"" << ticks[k].label << "\"}";
  out << "], \"asset_lowest\": " << assetLowest << ", \"asset_largest\": " << assetLargest << "}";
}

void drawHeatLegend(RgbaImage& image, const HeatLegend& legend, ColorMode mode) {
  const HeatMeasure measure = measureOf(mode);
  const uint32_t m = static_cast<uint32_t>(measure);
  const int w = int(image.width), h = int(image.height);
  const int margin = 16, barHeight = 10, bandTop = h - (barHeight + kTextHeight + 18);
  if (bandTop < 0 || w < 4 * margin) return;  // too small an image for a legend
  for (int y = bandTop; y < h; ++y)
    for (int x = 0; x < w; ++x) setPixel(image, x, y, {10, 11, 14}, 0.8f);
  const int x0 = margin, x1 = w - margin, barTop = bandTop + 5;
  for (int x = x0; x < x1; ++x) {
    const float t = (float(x - x0) + 0.5f) / float(x1 - x0);
    const gpu::vec3 c = gpu::cubistHeatColor(measure == HeatMeasure::Area, t);
    const std::array<uint8_t, 3> rgb = {uint8_t(std::lround(255.0f * c.x)), uint8_t(std::lround(255.0f * c.y)),
                                        uint8_t(std::lround(255.0f * c.z))};
    for (int y = barTop; y < barTop + barHeight; ++y) setPixel(image, x, y, rgb);
  }
  const double low = gpu::cubistHeatLow(m), high = gpu::cubistHeatHigh(m);
  // Every tick is marked; a label is drawn where it does not run into one drawn before it (the
  // two ends first), so a small image keeps the ends and as many between as fit.
  struct Label {
    int left, right;
    const std::string* text;
  };
  std::vector<Label> labels;
  for (const HeatLegend::Tick& tick : legend.ticks) {
    const double t = (scaleCoordinate(measure, tick.value) - low) / (high - low);
    const int x = x0 + int(std::lround(t * double(x1 - x0 - 1)));
    for (int y = barTop + barHeight; y < barTop + barHeight + 3; ++y) setPixel(image, x, y, {235, 235, 235});
    const int width = int(tick.label.size()) * kAdvance - kPixel;
    const int left = std::clamp(x - width / 2, 2, w - width - 2);
    labels.push_back({left, left + width, &tick.label});
  }
  std::vector<std::size_t> order;
  if (!labels.empty()) order = {0, labels.size() - 1};
  for (std::size_t k = 1; k + 1 < labels.size(); ++k) order.push_back(k);
  std::vector<const Label*> drawn;
  for (const std::size_t k : order) {
    const Label& l = labels[k];
    if (std::any_of(drawn.begin(), drawn.end(),
                    [&](const Label* d) { return l.left < d->right + kAdvance && d->left < l.right + kAdvance; }))
      continue;
    drawText(image, l.left, barTop + barHeight + 4, *l.text);
    drawn.push_back(&l);
  }
}

}  // namespace cubist::runtime
