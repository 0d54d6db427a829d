// Goldens of the sample asset that the CubistSampleAsset fixture bakes (bunny-small with
// its polycube): the displaced ACC surface shaded, as a wireframe of its tessellated
// triangles, and coloured by each base face's number of extraordinary corners (the paper's
// Fig. 12a); and the flat base mesh (--base). Tolerances as in golden_generated_test.cpp: a
// pixel fails above 2/255 in any channel; a case fails above 0.5% failing pixels or a mean
// error above 0.5/255.
#include <gtest/gtest.h>

#include "golden.h"

namespace cubist::test {
namespace {

const std::filesystem::path kSample = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/sample.cubist";

class SampleGolden : public ::testing::Test {
protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kSample)) << kSample << " is missing: the CubistSampleAsset fixture makes it";
  }
};

TEST_F(SampleGolden, AccShaded) { checkGolden({"sample-acc-shaded", kSample, {}, {}}); }

TEST_F(SampleGolden, AccWireframe) {
  checkGolden({"sample-acc-wireframe", kSample, {"--wireframe", "--tess", "4", "--width", "640", "--height", "640"}, {}});
}

TEST_F(SampleGolden, AccIrregular) {
  checkGolden({"sample-acc-irregular", kSample, {"--color", "irregular", "--azimuth", "-60"}, {}});
}

TEST_F(SampleGolden, BaseShaded) { checkGolden({"sample-base-shaded", kSample, {"--base"}, {}}); }

TEST_F(SampleGolden, BaseWireframe) { checkGolden({"sample-base-wireframe", kSample, {"--base", "--wireframe"}, {}}); }

// The morph sample (the same fixture): bunny-small blended 50/50 with its stretched copy.
const std::filesystem::path kMorph = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/morph.cubist";

TEST(MorphGolden, HalfWayToTheTarget) {
  ASSERT_TRUE(std::filesystem::exists(kMorph)) << kMorph << " is missing: the CubistSampleAsset fixture makes it";
  checkGolden({"morph-half", kMorph, {"--morph", "bunny-wide=0.5"}, {}});
}

// The painted morph sample: the whole target, scaled by weights painted from 0 at its left
// end to 1 at its right end, so only the right half stretches.
TEST(MorphGolden, PaintedWeightsAtFullWeight) {
  const std::filesystem::path painted = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/morph-painted.cubist";
  ASSERT_TRUE(std::filesystem::exists(painted)) << painted << " is missing: the CubistSampleAsset fixture makes it";
  checkGolden({"morph-painted", painted, {"--morph", "bunny-wide=1"}, {}});
}

// Meshes with handles (the same fixture): the generated torus and double torus and the
// sample 3holes, each baked from control points alone.
class GenusGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(GenusGolden, AccShaded) {
  const std::filesystem::path asset = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output" / (std::string(GetParam()) + ".cubist");
  ASSERT_TRUE(std::filesystem::exists(asset)) << asset << " is missing: the CubistSampleAsset fixture makes it";
  checkGolden({std::string(GetParam()) + "-acc-shaded", asset, {"--azimuth", "20", "--elevation", "35"}, {}});
}

INSTANTIATE_TEST_SUITE_P(Genus, GenusGolden, ::testing::Values("genus1", "genus2", "3holes"));

TEST(GenusBaseGolden, ThreeHolesPatches) {
  const std::filesystem::path asset = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/3holes.cubist";
  ASSERT_TRUE(std::filesystem::exists(asset)) << asset << " is missing: the CubistSampleAsset fixture makes it";
  checkGolden({"3holes-base-patches", asset, {"--base", "--color", "patches", "--wireframe", "--azimuth", "20",
                                              "--elevation", "35"}, {}});
}

}  // namespace
}  // namespace cubist::test
