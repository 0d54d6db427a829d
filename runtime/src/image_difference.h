#pragma once
// How far one rendered frame is from another of the same scene, for cubist-view
// --bench-scene: "faster" is only worth reporting at equal pictures. No Vulkan here.
#include <array>
#include <cstdint>

#include "cubist/runtime/view.h"

namespace cubist::runtime {

struct ImageDifference {
  // Pixels where either frame shows the object: any RGB channel differs from the background.
  // Pixels that are background in both say nothing about the object and would dilute the
  // measures (at 10% of the frame height they are over 99% of the image).
  uint64_t covered = 0;
  // Mean over the covered pixels and their three channels of |a - b|, in 1/255 units.
  double meanAbsolute = 0.0;
  // Covered pixels where some channel differs by more than the threshold (8/255 here), and
  // their share of the covered pixels (0 when none is covered).
  uint64_t overThreshold = 0;
  double overThresholdShare = 0.0;
};

// Compares the RGB of two RGBA8 frames of the same size (alpha ignored); `background` is
// the RGB the frames were cleared to, as read back. Throws std::invalid_argument when the
// sizes differ.
ImageDifference compareFrames(const RgbaImage& a, const RgbaImage& b, const std::array<uint8_t, 3>& background,
                              uint8_t threshold = 8);

// The share of the frame's rows in which some pixel's RGB differs from `background`: how much
// of the frame height the object takes.
double coveredHeightShare(const RgbaImage& image, const std::array<uint8_t, 3>& background);

}  // namespace cubist::runtime
