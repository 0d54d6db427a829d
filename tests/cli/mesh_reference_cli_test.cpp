// cubist-mesh-reference as the benchmark runs it: M simplified by meshoptimizer, level by level,
// each measured against M; and a missing mesh refused as cubist-bake refuses it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "run_process.h"

namespace fs = std::filesystem;
using cubist::test::runProcess;

namespace {

#ifdef CUBIST_MESH_REFERENCE_EXE
const char* const kExe = CUBIST_MESH_REFERENCE_EXE;
#else
const char* const kExe = nullptr;  // built without meshoptimizer
#endif

const fs::path kBunnyMesh = fs::path(CUBIST_CONTENT_DIR) / "meshes" / "bunny-small.off";

TEST(MeshReference, LevelsShrinkAndMoveAway) {
  if (!kExe) GTEST_SKIP() << "cubist-mesh-reference not built (no meshoptimizer)";
  const auto result = runProcess({kExe, "--mesh", kBunnyMesh.string(), "--max-hausdorff", "0.01"});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const nlohmann::json out = nlohmann::json::parse(result.output);
  const auto& levels = out.at("levels");
  ASSERT_EQ(levels.size(), 8u) << result.output;
  EXPECT_EQ(levels[0].at("triangles"), out.at("input_triangles"));
  EXPECT_EQ(levels[0].at("ratio"), 1.0);
  EXPECT_LT(levels[0].at("hausdorff").get<double>(), 1e-6);
  EXPECT_LT(levels[0].at("rms").get<double>(), 1e-6);
  double farthest = 0.0;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const auto& level = levels[i];
    const double hausdorff = level.at("hausdorff"), rms = level.at("rms");
    const std::size_t triangles = level.at("triangles"), vertices = level.at("vertices");
    EXPECT_GE(hausdorff, 0.0);
    EXPECT_LE(rms, hausdorff + 1e-12) << "level " << i;
    EXPECT_EQ(level.at("bytes").get<std::size_t>(), 12 * vertices + 6 * triangles);  // 16-bit indices here
    if (i == 0) continue;
    EXPECT_LT(triangles, levels[i - 1].at("triangles").get<std::size_t>()) << "level " << i;
    EXPECT_GT(rms, 0.0) << "level " << i;
    // Roughly increasing: fewer triangles never come much closer than the levels before.
    EXPECT_GE(hausdorff, 0.75 * farthest) << "level " << i;
    farthest = std::max(farthest, hausdorff);
  }
  EXPECT_GT(levels.back().at("hausdorff").get<double>(), 2.0 * levels[1].at("hausdorff").get<double>());
  // The fewest triangles within the bound, and none fewer within it.
  const auto& smallest = out.at("smallest_within");
  ASSERT_TRUE(smallest.is_object()) << result.output;
  EXPECT_LE(smallest.at("hausdorff").get<double>(), 0.01);
  for (const auto& level : levels)
    if (level.at("hausdorff").get<double>() <= 0.01) {
      EXPECT_GE(level.at("triangles").get<std::size_t>(), smallest.at("triangles").get<std::size_t>());
    }
}

TEST(MeshReference, MissingMeshIsRefused) {
  if (!kExe) GTEST_SKIP() << "cubist-mesh-reference not built (no meshoptimizer)";
  const std::string missing = (fs::path(CUBIST_TEST_OUTPUT_DIR) / "no-such-mesh.obj").string();
  const auto result = runProcess({kExe, "--mesh", missing});
  EXPECT_NE(result.exitCode, 0);
  EXPECT_EQ(result.output.rfind("cubist-mesh-reference: error: ", 0), 0u) << result.output;
  EXPECT_NE(result.output.find("no-such-mesh.obj"), std::string::npos) << result.output;
}

}  // namespace
