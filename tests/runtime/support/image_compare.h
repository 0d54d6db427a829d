#pragma once
// Golden-image comparison (OpenImageIO's ImageBufAlgo::compare) with stated tolerances.
#include <filesystem>
#include <string>

namespace cubist::test {

struct ImageTolerance {
  // A pixel fails when any channel differs by more than this (0..1 scale).
  float pixelThreshold = 2.0f / 255.0f;
  // The image fails when more than this fraction of its pixels fail ...
  double maxFailingFraction = 0.005;
  // ... or when the mean absolute channel difference exceeds this (a global tint or
  // brightness drift that stays under the per-pixel threshold everywhere).
  double maxMeanError = 0.5 / 255.0;
};

struct ImageComparison {
  bool passed = false;
  std::string summary;  // counts and errors, for the test log
};

// Compares `actual` against `golden`. On failure (or if the golden is missing or a
// different size) writes <name>.actual.png and <name>.diff.png (|a - g| amplified 8x) into
// `outputDir` and names them in the summary.
ImageComparison compareToGolden(const std::filesystem::path& actual, const std::filesystem::path& golden,
                                const ImageTolerance& tolerance, const std::filesystem::path& outputDir,
                                const std::string& name);

}  // namespace cubist::test
