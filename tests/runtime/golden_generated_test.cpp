// Goldens of an asset the test builds itself (an L-shaped polycube through the engine's
// polycube surface and asset writer), so they do not depend on the baker: the flat base mesh
// (--base) and the tessellated ACC surface.
//
// Tolerance (ImageTolerance defaults): a pixel fails if any channel differs by more than
// 2/255; a case fails if more than 0.5% of pixels fail or the mean channel error exceeds
// 0.5/255. Lavapipe renders bit-identically for a given build, so on the build that made
// the goldens the difference is 0; the slack absorbs rasterisation changes across Mesa
// updates along silhouettes and lines without hiding a changed camera, shading or mesh.
#include <gtest/gtest.h>

#include "golden.h"
#include "runtime_test_support.h"

namespace cubist::test {
namespace {

class GeneratedGolden : public ::testing::Test {
protected:
  static void SetUpTestSuite() { assetPath_ = writeTestAsset("l-shape.cubist", lShapeAsset()); }
  static std::filesystem::path assetPath_;
};
std::filesystem::path GeneratedGolden::assetPath_;

TEST_F(GeneratedGolden, LShapeBaseShaded) {
  checkGolden({"l-shape-base-shaded", assetPath_, {"--base"}, {}});
}

TEST_F(GeneratedGolden, LShapeBasePatchesWireframe) {
  // Another view (from below and behind) with every option that changes the image.
  checkGolden({"l-shape-base-patches-wireframe", assetPath_,
               {"--base", "--color", "patches", "--wireframe", "--azimuth", "-140", "--elevation", "-30", "--width",
                "480", "--height", "320"},
               {}});
}

TEST_F(GeneratedGolden, LShapeAccShaded) {
  // Screen-space levels, fractional-odd spacing: the defaults.
  checkGolden({"l-shape-acc-shaded", assetPath_, {}, {}});
}

TEST_F(GeneratedGolden, LShapeAccIrregularWireframe) {
  checkGolden({"l-shape-acc-irregular-wireframe", assetPath_,
               {"--color", "irregular", "--wireframe", "--tess", "6", "--spacing", "equal", "--azimuth", "-140",
                "--elevation", "-30", "--width", "480", "--height", "320"},
               {}});
}

}  // namespace
}  // namespace cubist::test
