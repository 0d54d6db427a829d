// cubist-mesh-reference as the benchmark runs it: M simplified by meshoptimizer, level by level,
// each measured against M; its levels written as binary PLY with levels.json (what cubist-view
// --bench-scene reads); and a missing mesh refused as cubist-bake refuses it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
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

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

uint32_t u32At(const std::string& bytes, std::size_t at) {
  uint32_t v = 0;
  for (int b = 0; b < 4; ++b) v |= uint32_t(static_cast<unsigned char>(bytes[at + b])) << (8 * b);
  return v;
}

// The exact header cubist-view's PLY reader takes, and the bytes after it: 12 per vertex, 13 per
// triangle (a count of 3, three indices in range).
void expectLevelPly(const fs::path& path, std::size_t vertices, std::size_t triangles) {
  SCOPED_TRACE(path.string());
  const std::string bytes = readBytes(path);
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
                             "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                             std::to_string(triangles) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  ASSERT_EQ(bytes.size(), header.size() + 12 * vertices + 13 * triangles);
  for (std::size_t i = 0; i < 3 * vertices; ++i) {
    const uint32_t bits = u32At(bytes, header.size() + 4 * i);
    float f = 0.0f;
    std::memcpy(&f, &bits, sizeof(f));
    ASSERT_TRUE(std::isfinite(f)) << "float " << i;
  }
  const std::size_t faces = header.size() + 12 * vertices;
  for (std::size_t t = 0; t < triangles; ++t) {
    ASSERT_EQ(bytes[faces + 13 * t], 3) << "face " << t;
    for (int k = 0; k < 3; ++k) ASSERT_LT(u32At(bytes, faces + 13 * t + 1 + 4 * k), vertices) << "face " << t;
  }
}

TEST(MeshReference, WritesLevelsAsPlyWithTheirDistances) {
  if (!kExe) GTEST_SKIP() << "cubist-mesh-reference not built (no meshoptimizer)";
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / "mesh-reference-levels";
  fs::remove_all(dir);
  const auto result = runProcess({kExe, "--mesh", kBunnyMesh.string(), "--write-levels", dir.string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const nlohmann::json out = nlohmann::json::parse(result.output);
  EXPECT_EQ(out.at("written"), (dir / "levels.json").string());
  const nlohmann::json written = nlohmann::json::parse(readBytes(dir / "levels.json"));
  EXPECT_EQ(written.at("format"), "cubist-mesh-levels");
  EXPECT_EQ(written.at("version"), 1);
  EXPECT_EQ(written.at("fill_holes"), false);
  // The hash the bake records as the asset's META inputs.mesh.
  EXPECT_EQ(written.at("mesh_content_hash").get<std::string>().rfind("xxh3:", 0), 0u);
  const double diagonal = written.at("diagonal");
  EXPECT_GT(diagonal, 0.0);
  const auto& input = written.at("input");
  EXPECT_EQ(input.at("file"), "input.ply");
  EXPECT_EQ(input.at("triangles"), out.at("input_triangles"));
  expectLevelPly(dir / "input.ply", input.at("vertices"), input.at("triangles"));
  const auto& levels = written.at("levels");
  ASSERT_EQ(levels.size(), out.at("levels").size());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const auto& level = levels[k];
    const auto& measured = out.at("levels")[k];
    SCOPED_TRACE("level " + std::to_string(k));
    EXPECT_EQ(level.at("file"), "level-" + std::to_string(k) + ".ply");
    EXPECT_EQ(level.at("ratio"), measured.at("ratio"));
    EXPECT_EQ(level.at("triangles"), measured.at("triangles"));
    EXPECT_EQ(level.at("hausdorff_relative"), measured.at("hausdorff"));
    EXPECT_NEAR(level.at("hausdorff").get<double>(), measured.at("hausdorff").get<double>() * diagonal, 1e-12);
    expectLevelPly(dir / level.at("file").get<std::string>(), level.at("vertices"), level.at("triangles"));
  }
  // The written input is M as the bake loads it: loaded again, nothing is left to clean.
  const auto again = runProcess({kExe, "--mesh", (dir / "input.ply").string()});
  ASSERT_EQ(again.exitCode, 0) << again.output;
  const nlohmann::json reloaded = nlohmann::json::parse(again.output);
  EXPECT_EQ(reloaded.at("input_triangles"), input.at("triangles"));
  EXPECT_EQ(reloaded.at("input_vertices"), input.at("vertices"));
}

TEST(MeshReference, UnwritableLevelsFolderIsRefused) {
  if (!kExe) GTEST_SKIP() << "cubist-mesh-reference not built (no meshoptimizer)";
  // A plain file where the folder should be.
  const fs::path blocker = fs::path(CUBIST_TEST_OUTPUT_DIR) / "mesh-reference-blocker";
  fs::remove_all(blocker);
  std::ofstream(blocker) << "not a folder";
  const auto result = runProcess({kExe, "--mesh", kBunnyMesh.string(), "--write-levels", blocker.string()});
  EXPECT_NE(result.exitCode, 0);
  EXPECT_EQ(result.output.rfind("cubist-mesh-reference: error: ", 0), 0u) << result.output;
  EXPECT_NE(result.output.find("mesh-reference-blocker"), std::string::npos) << result.output;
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
