// The windowed path (GLFW window, FIFO swapchain, frame loop) under a virtual X server,
// with validation on: it must present the requested frames and exit cleanly and silently.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime_test_support.h"

namespace cubist::test {
namespace {

TEST(ViewerWindow, PresentsFramesUnderXvfb) {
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

}  // namespace
}  // namespace cubist::test
