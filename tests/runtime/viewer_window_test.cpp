// The windowed path (GLFW window, FIFO swapchain, frame loop) under a virtual X server,
// with validation on: it must present the requested frames and exit cleanly and silently.
#include <gtest/gtest.h>

#include "runtime_test_support.h"

namespace cubist::test {
namespace {

TEST(ViewerWindow, PresentsFramesUnderXvfb) {
  const std::filesystem::path asset = writeTestAsset("window.cubist", lShapeAsset());
  ProcessResult run = runViewer({asset.string(), "--validate", "--wireframe", "--frames", "8", "--width", "320",
                                 "--height", "240"},
                                /*underXvfb=*/true);
  EXPECT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");
}

}  // namespace
}  // namespace cubist::test
