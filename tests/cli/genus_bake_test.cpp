// cubist-bake on meshes with handles, end to end: a torus and a double torus that the test
// generates (with their polycubes and control points), and the sample 3holes mesh. The
// assets written by the Writes* cases are what the runtime's genus goldens render (ctest
// fixture CubistSampleAsset). Also the errors a genus > 0 bake can meet.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include "cubist/engine/polycube.h"
#include "generated_meshes.h"
#include "run_process.h"

namespace fs = std::filesystem;
using cubist::test::runProcess;

namespace {

const fs::path kContent = CUBIST_CONTENT_DIR;
const fs::path kOutput = CUBIST_TEST_OUTPUT_DIR;

glm::dvec3 nearestVertex(const cubist::TriangleMesh& m, const glm::dvec3& p) {
  glm::dvec3 best = m.positions.front();
  for (const glm::dvec3& q : m.positions)
    if (glm::length(q - p) < glm::length(best - p)) best = q;
  return best;
}

class GenusBake : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = kOutput / "genus" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }

  // Writes the mesh, polycube and control points, bakes them into `asset` and returns the report.
  nlohmann::json bake(const cubist::TriangleMesh& mesh, const std::string& polycubeJson,
                      const glm::dvec3& polycubeFirst, const glm::dvec3& polycubeSecond, const fs::path& asset) {
    cubist::test::writeOff((dir_ / "mesh.off").string(), mesh);
    const fs::path polycube = write("polycube.json", polycubeJson);
    const fs::path strokes = write("strokes.json", cubist::test::controlPointsJson(nearestVertex(mesh, polycubeFirst), polycubeFirst,
                                                                                 nearestVertex(mesh, polycubeSecond), polycubeSecond));
    const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (dir_ / "mesh.off").string(), "--polycube",
                                    polycube.string(), "--strokes", strokes.string(), "--levels", "4", "-o",
                                    asset.string(), "--report", (dir_ / "report.json").string()});
    EXPECT_EQ(result.exitCode, 0) << result.output;
    std::ifstream in(dir_ / "report.json");
    return nlohmann::json::parse(in);
  }

  fs::path dir_;
};

// Eight cubes around an empty one: the torus's polycube, in the torus's xz plane.
const char* kRing = R"({"format": "cubist-polycube", "version": 1, "cell_size": 0.9,
  "origin": [-1.35, -0.45, -1.35], "cells": [[0,0,0], [1,0,0], [2,0,0], [0,0,1], [2,0,1],
  [0,0,2], [1,0,2], [2,0,2]]})";

void expectGoodMap(const nlohmann::json& r, int genus, double maxAngle, double maxArea, double maxHausdorff) {
  EXPECT_EQ(r["mesh"]["genus"], genus);
  EXPECT_EQ(r["polycube"]["genus"], genus);
  EXPECT_EQ(r["strokes"]["tunnel_loops"].size(), std::size_t(genus));
  const auto& map = r["polycube_map"];
  std::printf("genus %d: angle %.4f area %.4f flipped %d hausdorff %.5f patches %d\n", genus,
              map["angle_distortion"].get<double>(), map["area_distortion"].get<double>(),
              map["flipped_elements"].get<int>(), map["hausdorff"].get<double>(), map["patches"].get<int>());
  EXPECT_EQ(map["flipped_elements"], 0);
  EXPECT_LT(map["angle_distortion"].get<double>(), maxAngle);
  EXPECT_LT(map["area_distortion"].get<double>(), maxArea);
  EXPECT_LT(map["hausdorff"].get<double>(), maxHausdorff);
  EXPECT_EQ(r["displacement"]["dense_open_edges"], 0);
}

TEST_F(GenusBake, WritesTheTorusAsset) {
  const auto r = bake(cubist::test::torusMesh(1.0, 0.35, 96, 32), kRing, {-1.35, 0, 0}, {1.35, 0, 0},
                      kOutput / "genus1.cubist");
  // Measured: angle 1.154 (a round tube on square bars), area 1.068, Hausdorff 0.0008.
  expectGoodMap(r, 1, 1.18, 1.10, 0.002);
}

TEST_F(GenusBake, WritesTheDoubleTorusAsset) {
  // Two base quads per square side: a one-cell-thick slab is too thin for one.
  const std::string slab = cubist::test::slabWithHolesJson(2, 1, 0.5, {0, 0, 0}, 2);
  const auto mesh = cubist::test::roundedPolycubeMesh(cubist::parsePolycube(slab, "slab"), 3, 20);
  const auto r = bake(mesh, slab, {0, 0.75, 0.25}, {2.5, 0.75, 0.25}, kOutput / "genus2.cubist");
  // Measured: angle 1.003, area 1.002, Hausdorff 0.0018 (the mesh is its polycube rounded off).
  expectGoodMap(r, 2, 1.05, 1.03, 0.003);
}

// Tunnels side by side across the field between the given control points (at the x ends):
// a 2 x 2 grid of holes and a ring of 8, each on its own polycube (the slab the mesh was
// rounded from, two base quads a side as for the double torus).
TEST_F(GenusBake, TunnelsSideBySideInAGridMatchByPlace) {
  int size = 0;
  const std::string slab = cubist::test::slabWithHoleCellsJson(5, 5, 1, 0.5, cubist::test::gridOfHoles(size), 2);
  const auto mesh = cubist::test::roundedPolycubeMesh(cubist::parsePolycube(slab, "slab"), 3, 20);
  const auto r = bake(mesh, slab, {0, 1.25, 0.25}, {2.5, 1.25, 0.25}, dir_ / "grid.cubist");
  // Measured: angle 1.0007, area 1.0003, Hausdorff 0.0021.
  expectGoodMap(r, 4, 1.05, 1.03, 0.003);
}

TEST_F(GenusBake, ARingOfEightTunnelsMatchesByPlace) {
  int size = 0;
  const std::string slab = cubist::test::slabWithHoleCellsJson(9, 9, 1, 0.5, cubist::test::ringOfHoles(8, size), 2);
  const auto mesh = cubist::test::roundedPolycubeMesh(cubist::parsePolycube(slab, "slab"), 3, 20);
  const auto r = bake(mesh, slab, {0, 2.25, 0.25}, {4.5, 2.25, 0.25}, dir_ / "ring.cubist");
  // Measured: angle 1.0005, area 1.0003, Hausdorff 0.0012.
  expectGoodMap(r, 8, 1.05, 1.03, 0.003);
}

TEST_F(GenusBake, WithoutControlPointsIsRefused) {
  const fs::path strokes = write("strokes.json", R"({"format": "cubist-strokes", "version": 1, "strokes": []})");
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kContent / "meshes" / "3holes.off").string(),
                                  "--polycube", (kContent / "3holes.polycube.json").string(), "--strokes",
                                  strokes.string(), "-o", (dir_ / "out.cubist").string()});
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("strokes.json: the mesh has genus 3"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("control_points"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir_ / "out.cubist"));
}

TEST_F(GenusBake, ControlPointsOnOneVertexAreRefused) {
  const fs::path strokes = write("strokes.json", cubist::test::controlPointsJson({0, 0.488, 0.651}, {0.0625, 0.5, 0.65},
                                                                               {0, 0.488, 0.651}, {0.9375, 0.5, 0.65}));
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kContent / "meshes" / "3holes.off").string(),
                                  "--polycube", (kContent / "3holes.polycube.json").string(), "--strokes",
                                  strokes.string(), "-o", (dir_ / "out.cubist").string()});
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("land on the same vertex of the mesh"), std::string::npos) << result.output;
}

}  // namespace
