#include "image_difference.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace cubist::runtime {

ImageDifference compareFrames(const RgbaImage& a, const RgbaImage& b, const std::array<uint8_t, 3>& background,
                              uint8_t threshold) {
  const std::size_t pixels = std::size_t{a.width} * a.height;
  if (a.width != b.width || a.height != b.height || a.pixels.size() != 4 * pixels || b.pixels.size() != 4 * pixels)
    throw std::invalid_argument("compareFrames: frames of " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                " and " + std::to_string(b.width) + "x" + std::to_string(b.height) +
                                " (or of the wrong byte count)");
  ImageDifference d;
  uint64_t sum = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    const uint8_t* pa = &a.pixels[4 * p];
    const uint8_t* pb = &b.pixels[4 * p];
    bool covered = false;
    for (std::size_t c = 0; c < 3; ++c) covered = covered || pa[c] != background[c] || pb[c] != background[c];
    if (!covered) continue;
    ++d.covered;
    int largest = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const int diff = std::abs(int(pa[c]) - int(pb[c]));
      sum += uint64_t(diff);
      largest = std::max(largest, diff);
    }
    if (largest > threshold) ++d.overThreshold;
  }
  if (d.covered > 0) {
    d.meanAbsolute = double(sum) / (3.0 * double(d.covered));
    d.overThresholdShare = double(d.overThreshold) / double(d.covered);
  }
  return d;
}

double coveredHeightShare(const RgbaImage& image, const std::array<uint8_t, 3>& background) {
  if (image.height == 0) return 0.0;
  uint32_t rows = 0;
  for (uint32_t y = 0; y < image.height; ++y) {
    bool covered = false;
    for (uint32_t x = 0; x < image.width && !covered; ++x) {
      const uint8_t* p = &image.pixels[4 * (std::size_t{y} * image.width + x)];
      covered = p[0] != background[0] || p[1] != background[1] || p[2] != background[2];
    }
    rows += covered ? 1u : 0u;
  }
  return double(rows) / double(image.height);
}

}  // namespace cubist::runtime
