// Goldens of the sample asset that the CubistSampleAsset fixture bakes (bunny-small with
// its polycube). Tolerances as in golden_generated_test.cpp: a pixel fails above 2/255 in
// any channel; a case fails above 0.5% failing pixels or a mean error above 0.5/255.
#include <gtest/gtest.h>

#include "golden.h"

namespace cubist::test {
namespace {

const std::filesystem::path kSample = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/sample.cubist";

TEST(SampleGolden, Shaded) {
  ASSERT_TRUE(std::filesystem::exists(kSample)) << kSample << " is missing: the CubistSampleAsset fixture makes it";
  checkGolden({"sample-shaded", kSample, {}, {}});
}

TEST(SampleGolden, Wireframe) {
  ASSERT_TRUE(std::filesystem::exists(kSample)) << kSample << " is missing: the CubistSampleAsset fixture makes it";
  checkGolden({"sample-wireframe", kSample, {"--wireframe"}, {}});
}

}  // namespace
}  // namespace cubist::test
