// The windowed path (GLFW window, FIFO swapchain, frame loop) under a virtual X server,
// with validation on: it must present the requested frames and exit cleanly and silently,
// and its statistics overlay must show in what it presents.
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime_test_support.h"

namespace cubist::test {
namespace {

TEST(ViewerWindow, PresentsFramesUnderXvfb) {
  if (!xvfbRunAvailable()) GTEST_SKIP() << "xvfb-run is not installed";
  const std::filesystem::path asset = writeTestAsset("window.cubist", lShapeAsset());
  // The tessellated ACC surface (screen-space levels, then a uniform level with its
  // wireframe), and the flat base mesh.
  const std::vector<std::vector<std::string>> modes = {
      {}, {"--wireframe", "--tess", "7", "--color", "irregular"}, {"--base", "--wireframe"}};
  for (const std::vector<std::string>& mode : modes) {
    std::vector<std::string> args = {asset.string(), "--validate", "--frames", "8", "--width", "320", "--height", "240"};
    args.insert(args.end(), mode.begin(), mode.end());
    ProcessResult run = runViewer(args, /*underXvfb=*/true);
    EXPECT_EQ(run.exitCode, 0) << run.err;
    EXPECT_EQ(run.err, "");
  }
}

// Where two screenshots differ by more than a rounding step in any channel.
struct Difference {
  int pixels = 0;
  int minX = 1 << 30, minY = 1 << 30, maxX = -1, maxY = -1;
};

Difference differences(const PngPixels& a, const PngPixels& b) {
  Difference d;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const unsigned char* p = a.at(x, y);
      const unsigned char* q = b.at(x, y);
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(p[c]) - int(q[c])));
      if (worst <= 2) continue;
      ++d.pixels;
      d.minX = std::min(d.minX, x);
      d.minY = std::min(d.minY, y);
      d.maxX = std::max(d.maxX, x);
      d.maxY = std::max(d.maxY, y);
    }
  return d;
}

bool textColoured(const unsigned char* p) { return p[0] >= 220 && p[1] >= 220 && p[2] >= 220; }

// The last presented frame (--screenshot) with the overlay and without it: the two differ
// only in a block in the top-left corner (the overlay's panel at 10, 10), the block is mostly
// changed (the panel is filled) and holds the overlay's white text, and nothing else moved.
TEST(ViewerWindow, StatisticsOverlayShowsInThePresentedFrame) {
  if (!xvfbRunAvailable()) GTEST_SKIP() << "xvfb-run is not installed";
  const std::filesystem::path asset = writeTestAsset("window-overlay.cubist", lShapeAsset());
  constexpr int kWidth = 480, kHeight = 360;
  const auto screenshot = [&](bool overlay) {
    const std::filesystem::path png = runtimeOutputDir() / (overlay ? "window-overlay-on.png" : "window-overlay-off.png");
    std::filesystem::remove(png);
    // A uniform level keeps the frame cheap; the scene is the same in both runs either way.
    std::vector<std::string> args = {asset.string(), "--validate", "--frames", "6", "--width", std::to_string(kWidth),
                                     "--height", std::to_string(kHeight), "--tess", "4", "--screenshot", png.string()};
    if (!overlay) args.push_back("--no-overlay");
    const ProcessResult run = runViewer(args, /*underXvfb=*/true);
    EXPECT_EQ(run.exitCode, 0) << run.err;
    EXPECT_EQ(run.err, "");  // no validation messages
    return readPng(png);
  };
  const PngPixels on = screenshot(true);
  const PngPixels off = screenshot(false);
  ASSERT_EQ(on.width, kWidth);
  ASSERT_EQ(on.height, kHeight);
  ASSERT_EQ(off.width, kWidth);
  ASSERT_EQ(off.height, kHeight);

  const Difference d = differences(on, off);
  ASSERT_GT(d.pixels, 0) << "the overlay left no trace";
  // The panel starts 10 pixels in from the corner and, a dozen short lines of text, ends well
  // before the far edges: everything outside that block is the same scene.
  EXPECT_GE(d.minX, 8);
  EXPECT_GE(d.minY, 8);
  EXPECT_LE(d.minX, 12);
  EXPECT_LE(d.minY, 12);
  EXPECT_LT(d.maxX, kWidth * 4 / 5) << "differences reach x = " << d.maxX;
  EXPECT_LT(d.maxY, kHeight * 4 / 5) << "differences reach y = " << d.maxY;
  const int block = (d.maxX - d.minX + 1) * (d.maxY - d.minY + 1);
  EXPECT_GT(d.maxX - d.minX, 150);  // as wide as a line of numbers
  EXPECT_GT(d.maxY - d.minY, 100);  // as tall as several lines
  EXPECT_GT(d.pixels, block * 7 / 10) << d.pixels << " of " << block << " pixels changed";

  int text = 0;
  for (int y = d.minY; y <= d.maxY; ++y)
    for (int x = d.minX; x <= d.maxX; ++x)
      if (textColoured(on.at(x, y)) && !textColoured(off.at(x, y))) ++text;
  EXPECT_GT(text, 300) << "white text pixels in the overlay";
}

}  // namespace
}  // namespace cubist::test
