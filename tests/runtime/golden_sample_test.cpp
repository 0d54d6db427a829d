// Goldens of the sample asset that the CubistSampleAsset fixture bakes (bunny-small with
// its polycube): the displaced ACC surface shaded, as a wireframe of its tessellated
// triangles, and coloured by each base face's number of extraordinary corners (the paper's
// Fig. 12a); and the flat base mesh (--base). Tolerances as in golden_generated_test.cpp: a
// pixel fails above 2/255 in any channel; a case fails above 0.5% failing pixels or a mean
// error above 0.5/255.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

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

// The painted sample (the CubistPaintedAsset fixture, tests/paint/sample-strokes.json): a stroke
// over P, one on M and one on their morph, drawn by --color paint from the side they were
// painted on, close enough that a seam at a base-face edge (a texel two faces disagree on)
// would show along the strokes.
TEST(PaintGolden, StrokesAcrossBaseFaceEdges) {
  const std::filesystem::path painted = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/sample-painted.cubist";
  ASSERT_TRUE(std::filesystem::exists(painted)) << painted << " is missing: the CubistPaintedAsset fixture makes it";
  checkGolden({"sample-paint", painted, {"--color", "paint", "--azimuth", "0", "--elevation", "10"}, {}});
}

// The kit-bashed example (the CubistKitbashAsset fixture): spot with bunny-small's ears.
TEST(KitbashGolden, SpotWithBunnyEars) {
  const std::filesystem::path asset = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/kitbash.cubist";
  ASSERT_TRUE(std::filesystem::exists(asset)) << asset << " is missing: the CubistKitbashAsset fixture makes it";
  checkGolden({"kitbash-acc-shaded", asset, {"--azimuth", "150", "--elevation", "20"}, {}});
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

// Heat maps of two content bakes (the fixture's bunny-small and 3holes), each with its legend:
// the fixed scale's ends and tick labels, and the asset's own range, which must be what the
// bake's report.json says of the same measure (to the stored grid). bunny-small's known bad
// region is its ears: the angle distortion is worst where they leave the head.
struct HeatCase {
  const char* golden;
  const char* asset;  // in test-output, with NAME.report.json beside it
  const char* color;
  std::vector<std::string> camera;
  const char* scale;
  double low, high;
  std::vector<std::string> labels;
  double step;  // the stored values' grid, in the legend's quantity (area: of log2)
};

void PrintTo(const HeatCase& c, std::ostream* out) { *out << c.golden; }

class HeatGolden : public ::testing::TestWithParam<HeatCase> {};

TEST_P(HeatGolden, RendersWithItsLegend) {
  const HeatCase& c = GetParam();
  const std::filesystem::path dir = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output";
  const std::filesystem::path asset = dir / (std::string(c.asset) + ".cubist");
  const std::filesystem::path reportPath = dir / (std::string(c.asset) + ".report.json");
  ASSERT_TRUE(std::filesystem::exists(asset)) << asset << " is missing: the CubistSampleAsset fixture makes it";
  ASSERT_TRUE(std::filesystem::exists(reportPath)) << reportPath << " is missing: the CubistSampleAsset fixture makes it";
  std::string stats;
  std::vector<std::string> args = {"--color", c.color};
  args.insert(args.end(), c.camera.begin(), c.camera.end());
  checkGolden({c.golden, asset, args, {}, &stats});
  const nlohmann::json frame = nlohmann::json::parse(stats);
  ASSERT_TRUE(frame.contains("legend")) << stats;
  const nlohmann::json& legend = frame["legend"];
  EXPECT_EQ(legend["measure"], c.color);
  EXPECT_EQ(legend["scale"], c.scale);
  EXPECT_DOUBLE_EQ(legend["low"].get<double>(), c.low);
  EXPECT_DOUBLE_EQ(legend["high"].get<double>(), c.high);
  std::vector<std::string> labels;
  for (const nlohmann::json& tick : legend["ticks"]) labels.push_back(tick["label"]);
  EXPECT_EQ(labels, c.labels);

  std::ifstream in(reportPath);
  const nlohmann::json report = nlohmann::json::parse(in);
  const double reported = report["heat_maps"][c.color]["largest"].get<double>();
  const double lowest = legend["asset_lowest"].get<double>(), largest = legend["asset_largest"].get<double>();
  if (std::string(c.color) == "area") {
    // The report gives the paper's (r + 1/r) / 2 of the worst ratio r; the legend the ratios.
    const double r = std::max(largest, 1.0 / lowest);
    EXPECT_NEAR(0.5 * (r + 1.0 / r), reported, reported * (std::exp2(c.step) - 1.0)) << stats;
    EXPECT_LT(lowest, 1.0);
    EXPECT_GT(largest, 1.0);
  } else {
    EXPECT_NEAR(largest, reported, c.step) << stats;
    EXPECT_GE(lowest, c.low - c.step);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Content, HeatGolden,
    ::testing::Values(
        HeatCase{"sample-heat-angle", "sample", "angle", {"--azimuth", "-60"}, "viridis", 1.0, 1.5,
                 {"1.0", "1.1", "1.2", "1.3", "1.4", "1.5"}, 1.0 / 64.0},
        HeatCase{"sample-heat-distance", "sample", "distance", {"--azimuth", "150", "--elevation", "10"}, "viridis", 0.0,
                 0.005, {"0%", "0.1%", "0.2%", "0.3%", "0.4%", "0.5%"}, 1.0 / 16384.0},
        HeatCase{"3holes-heat-area", "3holes", "area", {"--azimuth", "20", "--elevation", "35"}, "RdBu", 0.5, 2.0,
                 {"0.5x", "0.71x", "1x", "1.41x", "2x"}, 1.0 / 32.0}),
    [](const ::testing::TestParamInfo<HeatCase>& param) {
      std::string name = param.param.golden;
      std::erase(name, '-');
      return name;
    });

}  // namespace
}  // namespace cubist::test
