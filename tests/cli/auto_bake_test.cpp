// Zero-input bakes: cubist-bake with a mesh and nothing else builds its own polycube (and
// control points for a mesh with handles), bakes, and writes both beside the asset; a second
// bake from the written files gives the same asset byte for byte.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <nlohmann/json.hpp>

#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/pipeline/bake.h"
#include "cubist/engine/polycube.h"
#include "generated_meshes.h"
#include "run_process.h"

namespace fs = std::filesystem;
using cubist::test::runProcess;

namespace {

const fs::path kMeshes = fs::path(CUBIST_CONTENT_DIR) / "meshes";

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class AutomaticBake : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::path(CUBIST_TEST_OUTPUT_DIR) / "auto" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // Small settings keep the tests quick: about 200 base faces, 4 levels.
  nlohmann::json bake(const fs::path& mesh, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {CUBIST_BAKE_EXE, "--mesh", mesh.string(), "--base-faces", "200", "--levels",
                                     "4", "-o", (dir_ / "out.cubist").string(), "--report", (dir_ / "report.json").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto result = runProcess(args);
    EXPECT_EQ(result.exitCode, 0) << result.output;
    std::ifstream in(dir_ / "report.json");
    return nlohmann::json::parse(in);
  }

  // The issue's settings (cubist-bake's defaults: about 500 squares, 5 levels).
  nlohmann::json bakeAtTheIssuesSettings(const fs::path& mesh, std::vector<std::string> extra = {}) {
    // A zero-input bake will not overwrite the polycube.json and strokes.json an earlier one wrote.
    fs::remove(dir_ / "out.polycube.json");
    fs::remove(dir_ / "out.strokes.json");
    std::vector<std::string> args = {CUBIST_BAKE_EXE, "--mesh", mesh.string(), "-o", (dir_ / "out.cubist").string(),
                                     "--report", (dir_ / "report.json").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto result = runProcess(args);
    EXPECT_EQ(result.exitCode, 0) << result.output;
    std::ifstream in(dir_ / "report.json");
    return nlohmann::json::parse(in);
  }

  // A bake at the issue's settings through the library (bake.h), with a simplified map bar
  // other than the default; the report it writes.
  nlohmann::json bakeInProcess(const fs::path& mesh, const cubist::SimplifiedMapBar& bar) {
    fs::remove(dir_ / "out.polycube.json");
    fs::remove(dir_ / "out.strokes.json");
    cubist::BakeSettings settings;
    settings.meshPath = mesh;
    settings.outputPath = dir_ / "out.cubist";
    settings.reportPath = dir_ / "report.json";
    settings.automatic.simplifiedMapBar = bar;
    std::vector<std::string> heard;  // the progress a caller such as the editor shows
    settings.onStage = [&](const std::string& stage) { heard.push_back(stage); };
    cubist::runBake(settings);
    std::ifstream in(dir_ / "report.json");
    const nlohmann::json report = nlohmann::json::parse(in);
    // Every stage of the kept bake was announced as it began (a compared bake's too, so more).
    EXPECT_GE(heard.size(), report["stages"].size());
    for (const auto& stage : report["stages"])
      EXPECT_NE(std::find(heard.begin(), heard.end(), stage["name"].get<std::string>()), heard.end()) << stage["name"];
    return report;
  }

  // Bakes `mesh` again with the polycube.json and strokes.json the last bake wrote beside
  // out.cubist, at the defaults, and expects the same asset byte for byte.
  void expectRebakeFromTheWrittenFilesIsIdentical(const fs::path& mesh) {
    fs::rename(dir_ / "out.cubist", dir_ / "first.cubist");
    const auto again = runProcess({CUBIST_BAKE_EXE, "--mesh", mesh.string(), "--polycube",
                                   (dir_ / "out.polycube.json").string(), "--strokes",
                                   (dir_ / "out.strokes.json").string(), "-o", (dir_ / "second.cubist").string()});
    ASSERT_EQ(again.exitCode, 0) << again.output;
    EXPECT_TRUE(bytesOf(dir_ / "first.cubist") == bytesOf(dir_ / "second.cubist"))
        << "the re-bake from the written polycube and strokes differs";
  }

  // The cells of the polycube a zero-input bake of `mesh` writes unsimplified (--polycube-only at
  // --simplify-tolerance 0): what a simplified polycube's "unsimplified" cells must give back.
  // One face per square (--max-corners 0): --polycube-only makes no map, so it cannot fall back
  // from a coarse polycube as the bakes these are compared with (spot, the cow) do.
  std::vector<glm::ivec3> unsimplifiedCells(const fs::path& mesh) {
    fs::remove(dir_ / "out.polycube.json");
    fs::remove(dir_ / "out.strokes.json");
    const auto plain = runProcess({CUBIST_BAKE_EXE, "--mesh", mesh.string(), "--simplify-tolerance", "0",
                                   "--max-corners", "0", "--polycube-only", "-o", (dir_ / "out.cubist").string()});
    EXPECT_EQ(plain.exitCode, 0) << plain.output;
    return cubist::parsePolycube(bytesOf(dir_ / "out.polycube.json"), "unsimplified").cells;
  }

  void expectAutomaticAndFlipFree(const nlohmann::json& r, int genus) {
    EXPECT_EQ(r["polycube"]["source"], "automatic");
    EXPECT_EQ(r["strokes"]["source"], "automatic");
    EXPECT_EQ(r["polycube"]["genus"], genus);
    EXPECT_EQ(r["strokes"]["tunnel_loops"].size(), std::size_t(genus));
    // About the 200 base faces asked for: squares split base_split x base_split (the corner
    // budget splits the generated torus's 72 squares 2 x 2).
    EXPECT_GT(r["base_mesh"]["faces"].get<int>(), 100);
    EXPECT_LT(r["base_mesh"]["faces"].get<int>(), 400);
    const int split = r["polycube"]["base_split"].get<int>();
    EXPECT_EQ(r["base_mesh"]["faces"].get<int>(), r["polycube"]["squares"].get<int>() * split * split);
    EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
    // The relaxation is on; with it the distortion is inside the issue's bounds (angle 1.15,
    // area 1.25) even at these small settings (measured 1.04-1.07 for both).
    EXPECT_EQ(r["polycube_map"]["relaxed"], true);
    EXPECT_GT(r["polycube_map"]["relaxation_iterations"].get<int>(), 0);
    EXPECT_LT(r["polycube_map"]["angle_distortion"].get<double>(), 1.1);
    EXPECT_LT(r["polycube_map"]["area_distortion"].get<double>(), 1.12);
    std::printf("automatic genus %d: %d squares, angle %.4f area %.4f hausdorff %.5f\n", genus,
                r["polycube"]["squares"].get<int>(), r["polycube_map"]["angle_distortion"].get<double>(),
                r["polycube_map"]["area_distortion"].get<double>(), r["polycube_map"]["hausdorff"].get<double>());
    EXPECT_TRUE(fs::exists(dir_ / "out.polycube.json"));
    EXPECT_TRUE(fs::exists(dir_ / "out.strokes.json"));
  }

  fs::path dir_;
};

TEST_F(AutomaticBake, TorusIsFlipFreeAndRebakesBitIdentical) {
  cubist::test::writeOff((dir_ / "torus.off").string(), cubist::test::torusMesh(1.0, 0.35, 96, 32));
  const auto r = bake(dir_ / "torus.off");
  expectAutomaticAndFlipFree(r, 1);
  EXPECT_LT(r["polycube_map"]["hausdorff"].get<double>(), 0.002);  // measured 0.0006

  fs::rename(dir_ / "out.cubist", dir_ / "first.cubist");
  const auto again = runProcess({CUBIST_BAKE_EXE, "--mesh", (dir_ / "torus.off").string(), "--polycube",
                                 (dir_ / "out.polycube.json").string(), "--strokes", (dir_ / "out.strokes.json").string(),
                                 "--levels", "4", "-o", (dir_ / "second.cubist").string()});
  ASSERT_EQ(again.exitCode, 0) << again.output;
  const std::string first = bytesOf(dir_ / "first.cubist"), second = bytesOf(dir_ / "second.cubist");
  EXPECT_GT(first.size(), 1000u);
  EXPECT_TRUE(first == second) << "the re-bake from the written polycube and strokes differs";
}

// A flat open sheet (an ellipse of semi-axes 2 and 1 in z = 0, as 2D test shapes are): its
// hole's fair patch would be the sheet's own other side, a surface of no volume (14,263 flips
// before); inflated into a dome it bakes flip-free.
TEST_F(AutomaticBake, AFlatSheetWithFillHolesIsInflatedAndFlipFree) {
  constexpr int rings = 12, around = 48;
  cubist::TriangleMesh sheet;
  sheet.positions.push_back({0.0, 0.0, 0.0});
  for (int i = 1; i <= rings; ++i)
    for (int j = 0; j < around; ++j) {
      const double t = 2.0 * std::numbers::pi * j / around, r = double(i) / rings;
      sheet.positions.push_back({2.0 * r * std::cos(t), r * std::sin(t), 0.0});
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>(i == 0 ? 0 : 1 + (i - 1) * around + (j % around)); };
  for (int j = 0; j < around; ++j) sheet.triangles.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < around; ++j) {
      sheet.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      sheet.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  cubist::test::writeOff((dir_ / "sheet.off").string(), sheet);
  const auto r = bake(dir_ / "sheet.off", {"--fill-holes"});
  EXPECT_EQ(r["mesh"]["holes_filled"], 1);
  EXPECT_EQ(r["mesh"]["holes_inflated"], 1);
  expectAutomaticAndFlipFree(r, 0);
  EXPECT_LT(r["polycube_map"]["angle_distortion"].get<double>(), 1.10);  // measured 1.047
  EXPECT_LT(r["polycube_map"]["area_distortion"].get<double>(), 1.10);   // measured 1.038
  EXPECT_LT(r["polycube_map"]["hausdorff"].get<double>(), 0.01);         // measured 0.0053
}

TEST_F(AutomaticBake, ThreeHolesIsFlipFree) {
  const auto r = bake(kMeshes / "3holes.off");
  expectAutomaticAndFlipFree(r, 3);
  EXPECT_LT(r["polycube_map"]["hausdorff"].get<double>(), 0.006);  // measured 0.0028
}

// Generated slabs of genus 1 to 8 (holes in a row, a 2 x 2 grid, rings of 5 to 8), their
// corners rounded off: zero-input bakes, where the control points go to the x ends and so
// tunnels sit side by side across the field from genus 4 on. They are flip-free, and a
// failure never asks the user to move control points they never gave.
class GeneratedGenus : public AutomaticBake, public ::testing::WithParamInterface<int> {};

TEST_P(GeneratedGenus, ZeroInputBakeIsFlipFree) {
  const int genus = GetParam();
  int width = 0, height = 0;
  const std::vector<glm::ivec2> holes = cubist::test::holesOfGenus(genus, width, height);
  const cubist::Polycube slab =
      cubist::parsePolycube(cubist::test::slabWithHoleCellsJson(width, height, 1, 0.5, holes), "slab");
  cubist::test::writeOff((dir_ / "slab.off").string(), cubist::test::roundedPolycubeMesh(slab, 3, 20));
  std::vector<std::string> args = {CUBIST_BAKE_EXE, "--mesh", (dir_ / "slab.off").string(), "--base-faces", "200",
                                   "--levels", "4", "-o", (dir_ / "out.cubist").string(), "--report",
                                   (dir_ / "report.json").string()};
  const auto result = runProcess(args);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_EQ(result.output.find("move the control points"), std::string::npos) << result.output;
  std::ifstream in(dir_ / "report.json");
  const auto r = nlohmann::json::parse(in);
  const auto& map = r["polycube_map"];
  std::printf("generated genus %d: %d squares, angle %.4f area %.4f flipped %d hausdorff %.5f\n", genus,
              r["polycube"]["squares"].get<int>(), map["angle_distortion"].get<double>(),
              map["area_distortion"].get<double>(), map["flipped_elements"].get<int>(), map["hausdorff"].get<double>());
  EXPECT_EQ(r["mesh"]["genus"], genus);
  EXPECT_EQ(r["polycube"]["genus"], genus);
  EXPECT_EQ(r["strokes"]["tunnel_loops"].size(), std::size_t(genus));
  EXPECT_TRUE(r["strokes"]["control_point_placement"] == "outermost" ||
              r["strokes"]["control_point_placement"] == "end_middle");
  EXPECT_EQ(map["flipped_elements"], 0);
  // The zero-input aim (docs/design/automatic-polycube.md): a one-cell-thick slab with eight
  // holes at 200 squares is near it on angle (measured up to 1.103), well within on area.
  EXPECT_LT(map["angle_distortion"].get<double>(), 1.15);
  EXPECT_LT(map["area_distortion"].get<double>(), 1.25);
  EXPECT_LT(map["hausdorff"].get<double>(), 0.006);
}

// The ring of 8 re-baked from the polycube.json and strokes.json its zero-input bake wrote:
// control points given now, on a voxelised polycube a cell or so off the mesh, with tunnels
// side by side (refused before: "tunnel 5 is tunnel 3 by field value on the polycube but
// tunnel 4 on the mesh; move the control points ..."); the same asset byte for byte.
TEST_F(AutomaticBake, ARingOfEightHolesRebakesFromItsWrittenFilesBitIdentical) {
  int size = 0;
  const cubist::Polycube slab = cubist::parsePolycube(
      cubist::test::slabWithHoleCellsJson(9, 9, 1, 0.5, cubist::test::ringOfHoles(8, size)), "slab");
  cubist::test::writeOff((dir_ / "ring.off").string(), cubist::test::roundedPolycubeMesh(slab, 3, 20));
  const auto r = bake(dir_ / "ring.off");
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  fs::rename(dir_ / "out.cubist", dir_ / "first.cubist");
  const auto again = runProcess({CUBIST_BAKE_EXE, "--mesh", (dir_ / "ring.off").string(), "--polycube",
                                 (dir_ / "out.polycube.json").string(), "--strokes", (dir_ / "out.strokes.json").string(),
                                 "--levels", "4", "-o", (dir_ / "second.cubist").string()});
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_TRUE(bytesOf(dir_ / "first.cubist") == bytesOf(dir_ / "second.cubist"))
      << "the re-bake from the written polycube and strokes differs";
}

INSTANTIATE_TEST_SUITE_P(Slabs, GeneratedGenus, ::testing::Range(1, 9),
                         [](const ::testing::TestParamInfo<int>& shape) { return "Genus" + std::to_string(shape.param); });

TEST_F(AutomaticBake, SpotIsFlipFree) {
  const auto r = bake(kMeshes / "spot.obj");
  expectAutomaticAndFlipFree(r, 0);
  // Measured 0.045: at 200 squares the horns and ears are a cell or less, not yet the
  // issue's 0.006 (500 squares, 5 levels reach 0.0009).
  EXPECT_LT(r["polycube_map"]["hausdorff"].get<double>(), 0.06);
}

// By default the polycube's cells that spot's surface crosses near their centre take the state
// with fewer irregular lattice vertices (248 -> 152 at 0.25), and the map made on the
// voxelisation is carried to it: most grid vertices keep their images, the new squares' are laid
// onto the old ones', and the bake still meets the issue's numbers (measured 1.058 / 1.058 / 0 /
// 0.0040). The written polycube.json names the cells that give back the voxelisation, which is
// the unsimplified bake's polycube cell for cell, so a re-bake from the written files carries
// the same way and gives the same asset.
TEST_F(AutomaticBake, SpotIsSimplifiedByDefaultItsMapCarriedAndRebakesBitIdentical) {
  const auto r = bakeAtTheIssuesSettings(kMeshes / "spot.obj");
  const auto& simplification = r["polycube"]["simplification"];
  EXPECT_EQ(simplification["tolerance"], 0.25);
  EXPECT_EQ(simplification["kept_tolerance"], 0.25);
  EXPECT_EQ(simplification["dropped"], false);
  ASSERT_EQ(simplification["tried"].size(), 1u);
  EXPECT_EQ(simplification["tried"][0]["missed"], "");
  EXPECT_GE(simplification["offered"].size(), 2u);
  EXPECT_GT(simplification["cells_changed"].get<int>(), 0);
  EXPECT_LT(simplification["irregularity_after"].get<int>(), simplification["irregularity_before"].get<int>() * 3 / 4);
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  EXPECT_LE(r["polycube_map"]["angle_distortion"].get<double>(), 1.15);
  EXPECT_LE(r["polycube_map"]["area_distortion"].get<double>(), 1.25);
  EXPECT_LE(r["polycube_map"]["hausdorff"].get<double>(), 0.006);
  const int carried = r["polycube_map"]["carried_vertices"], filled = r["polycube_map"]["filled_vertices"];
  EXPECT_EQ(carried + filled, r["polycube_map"]["grid_vertices"].get<int>());
  EXPECT_GT(carried, filled * 5);
  EXPECT_GT(filled, 0);
  EXPECT_TRUE(r["polycube"].contains("map_made_on_unsimplified"));
  std::printf("simplified spot: irregularity %d -> %d, %d irregular base vertices, %d of %d grid vertices filled\n",
              simplification["irregularity_before"].get<int>(), simplification["irregularity_after"].get<int>(),
              r["base_mesh"]["irregular_vertices"].get<int>(), filled, carried + filled);
  const cubist::Polycube written = cubist::parsePolycube(bytesOf(dir_ / "out.polycube.json"), "out.polycube.json");
  ASSERT_TRUE(cubist::hasUnsimplified(written));

  expectRebakeFromTheWrittenFilesIsIdentical(kMeshes / "spot.obj");
  EXPECT_EQ(cubist::unsimplifiedPolycube(written).cells, unsimplifiedCells(kMeshes / "spot.obj"));
}

// The issue's quality item: on the content models the automatic result is flip-free and within
// 10% of the hand-made polycube's angle and area distortion. Measured with the simplified
// default: spot 1.058 / 1.058 against its content polycube's 1.035 / 1.042, 3holes 1.046 / 1.027
// against 1.037 / 1.009 (bunny-small 1.074 / 1.061 against 1.130 / 1.763 and the armadillo
// 1.124 / 1.089 against 1.081 / 1.053, by tools/bench, are not baked here for the time).
TEST_F(AutomaticBake, SpotAndThreeHolesAreWithinTenPercentOfTheirHandMadePolycubes) {
  for (const std::string name : {"spot", "3holes"}) {
    SCOPED_TRACE(name);
    const fs::path mesh = kMeshes / (name == "spot" ? "spot.obj" : "3holes.off");
    const auto automatic = bakeAtTheIssuesSettings(mesh);
    const fs::path content = fs::path(CUBIST_CONTENT_DIR);
    const auto handMade = runProcess({CUBIST_BAKE_EXE, "--mesh", mesh.string(), "--polycube",
                                      (content / (name + ".polycube.json")).string(), "--strokes",
                                      (content / (name + ".strokes.json")).string(), "-o",
                                      (dir_ / "hand.cubist").string(), "--report", (dir_ / "hand.json").string()});
    ASSERT_EQ(handMade.exitCode, 0) << handMade.output;
    std::ifstream in(dir_ / "hand.json");
    const nlohmann::json hand = nlohmann::json::parse(in);
    EXPECT_EQ(automatic["polycube"]["source"], "automatic");
    EXPECT_EQ(automatic["polycube_map"]["flipped_elements"], 0);
    for (const char* measure : {"angle_distortion", "area_distortion"})
      EXPECT_LE(automatic["polycube_map"][measure].get<double>(), 1.1 * hand["polycube_map"][measure].get<double>())
          << measure;
    std::printf("%s: automatic %.3f / %.3f, hand-made %.3f / %.3f\n", name.c_str(),
                automatic["polycube_map"]["angle_distortion"].get<double>(),
                automatic["polycube_map"]["area_distortion"].get<double>(),
                hand["polycube_map"]["angle_distortion"].get<double>(), hand["polycube_map"]["area_distortion"].get<double>());
  }
}

// A carried map that misses the bar (AutomaticPolycubeSettings::simplifiedMapBar; by default
// the zero-input numbers) makes the bake try the simplification at half the tolerance, carried
// from the same map. Spot at a bar of angle 1.05: 1.058 at 0.25, 1.039 at 0.125, which is kept.
TEST_F(AutomaticBake, WhereTheCarriedMapMissesTheBarALighterSimplificationIsTried) {
  const auto r = bakeInProcess(kMeshes / "spot.obj", {1.05, 1.25, 0.006});
  const auto& simplification = r["polycube"]["simplification"];
  ASSERT_EQ(simplification["tried"].size(), 2u);
  EXPECT_NE(simplification["tried"][0]["missed"].get<std::string>().find("angle distortion"), std::string::npos);
  EXPECT_GT(simplification["tried"][0]["angle_distortion"].get<double>(), 1.05);
  EXPECT_EQ(simplification["tried"][1]["missed"], "");
  EXPECT_EQ(simplification["kept_tolerance"], 0.125);
  EXPECT_EQ(simplification["dropped"], false);
  EXPECT_EQ(simplification["cells_changed"], simplification["offered"][1]["cells_changed"]);
  EXPECT_LE(r["polycube_map"]["angle_distortion"].get<double>(), 1.05);
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  EXPECT_FALSE(r["warnings"].empty());  // the try that missed
}

// Where no carried map meets the bar, the voxelisation and its own map are kept, with the
// polycube.json and strokes.json the unsimplified bake writes, byte for byte. bunny-small at a
// bar of angle 1.06: its carried maps measured 1.074, 1.068 and 1.068, its own map 1.053.
TEST_F(AutomaticBake, WhereNoCarriedMapMeetsTheBarTheVoxelisationIsKept) {
  const auto r = bakeInProcess(kMeshes / "bunny-small.off", {1.06, 1.25, 0.006});
  const auto& simplification = r["polycube"]["simplification"];
  EXPECT_EQ(simplification["dropped"], true);
  EXPECT_TRUE(simplification["kept_tolerance"].is_null());
  EXPECT_EQ(simplification["cells_changed"], 0);
  EXPECT_EQ(simplification["irregularity_after"], simplification["irregularity_before"]);
  ASSERT_EQ(simplification["tried"].size(), simplification["offered"].size());
  for (const auto& tried : simplification["tried"]) {
    EXPECT_GT(tried["angle_distortion"].get<double>(), 1.06);
    EXPECT_NE(tried["missed"].get<std::string>().find("angle distortion"), std::string::npos);
  }
  EXPECT_LE(r["polycube_map"]["angle_distortion"].get<double>(), 1.06);
  EXPECT_FALSE(r["polycube"].contains("map_made_on_unsimplified"));
  EXPECT_FALSE(r["polycube_map"].contains("carried_vertices"));
  const std::string asset = bytesOf(dir_ / "out.cubist"), polycube = bytesOf(dir_ / "out.polycube.json"),
                    strokes = bytesOf(dir_ / "out.strokes.json");

  bakeAtTheIssuesSettings(kMeshes / "bunny-small.off", {"--simplify-tolerance", "0"});
  EXPECT_TRUE(bytesOf(dir_ / "out.cubist") == asset) << "the kept bake differs from the unsimplified one";
  EXPECT_TRUE(bytesOf(dir_ / "out.polycube.json") == polycube);
  EXPECT_TRUE(bytesOf(dir_ / "out.strokes.json") == strokes);
}

// A polycube.json's "unsimplified" cells that do not give back a valid polycube (an edit that
// left it two pieces) fail the bake with the polycube error, naming what the map is made on, and
// nothing is written.
TEST_F(AutomaticBake, AnUnsimplifiedPolycubeThatIsNotValidIsRefused) {
  std::ofstream(dir_ / "bad.polycube.json")
      << R"({"format": "cubist-polycube", "version": 1, "cell_size": 0.5, "origin": [-0.5, -0.5, -0.5],
           "cells": [[0,0,0], [1,0,0], [2,0,0]],
           "unsimplified": {"add_cells": [], "remove_cells": [[1,0,0]]}})";
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "spot.obj").string(), "--polycube",
                                  (dir_ / "bad.polycube.json").string(), "-o", (dir_ / "out.cubist").string()});
  EXPECT_NE(result.exitCode, 0);
  EXPECT_NE(result.output.find("bad.polycube.json's unsimplified polycube"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("not face-connected"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir_ / "out.cubist"));
}

// The cow at the issue's settings. Its tail hangs 0.01-0.02 from the rump, less than half a
// cell: voxelised, the rump's cube faces lay beside both and the map left the tail uncovered
// (0.0886 of the diagonal, and 7% of M's samples too far for the capture to run). Given a
// column of its own beside a slot, with a closed stroke around its middle, the whole cow is
// covered: flip-free within the issue's numbers (measured 1.141 / 1.103 / 0.0052 unsimplified;
// by default the map is carried to the lightest simplification, 3 cells, 1.146 / 1.106 /
// 0.0052). A second bake from the written polycube.json and strokes.json, which now carry the
// stroke's points (and the simplification's cells), gives the same asset byte for byte.
TEST_F(AutomaticBake, TheCowsTailGetsAColumnAndAStrokeAndTheCowMeetsTheIssuesNumbers) {
  const nlohmann::json r = bakeAtTheIssuesSettings(kMeshes / "cow.off");
  EXPECT_EQ(r["polycube"]["thin_parts_separated"], 1);
  EXPECT_EQ(r["polycube"]["thin_parts_unmatched"], 0);
  EXPECT_EQ(r["strokes"]["strokes_in_file"], 1);
  EXPECT_EQ(r["polycube_map"]["lattice_samples"], true);
  EXPECT_EQ(r["polycube_map"]["relaxed"], true);
  EXPECT_EQ(r["polycube_map"]["capture_skipped"], false);
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  EXPECT_LT(r["polycube_map"]["angle_distortion"].get<double>(), 1.15);
  EXPECT_LT(r["polycube_map"]["area_distortion"].get<double>(), 1.25);
  EXPECT_LT(r["polycube_map"]["hausdorff"].get<double>(), 0.006);
  const auto strokes = nlohmann::json::parse(bytesOf(dir_ / "out.strokes.json"));
  ASSERT_EQ(strokes["strokes"].size(), 1u);
  EXPECT_EQ(strokes["strokes"][0]["closed"], true);

  expectRebakeFromTheWrittenFilesIsIdentical(kMeshes / "cow.off");
}

// Where a separated part's stroke does not cut M and P alike once the lattice samples are added
// (the cow at 550 squares: an annulus on P), cubist-bake builds the polycube again without the
// column and says so, instead of failing on strokes it wrote itself.
TEST_F(AutomaticBake, AThinPartWhoseStrokeDoesNotSegmentIsLeftToTheMap) {
  fs::remove(dir_ / "out.polycube.json");
  fs::remove(dir_ / "out.strokes.json");
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "cow.off").string(), "--base-faces", "550",
                                  "--polycube-only", "-o", (dir_ / "out.cubist").string(), "--report",
                                  (dir_ / "report.json").string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("building the polycube without their columns"), std::string::npos) << result.output;
  std::ifstream in(dir_ / "report.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  EXPECT_EQ(r["polycube"]["thin_parts_separated"], 0);
  EXPECT_EQ(r["polycube"]["thin_parts_unmatched"], 1);
  const auto strokes = nlohmann::json::parse(bytesOf(dir_ / "out.strokes.json"));
  EXPECT_TRUE(strokes["strokes"].empty());
}

// Morph targets on a simplified polycube.json: each mesh's map is made on the unsimplified
// polycube and carried to the simplified one, so the target's grid is the first mesh's (the
// same vertices, which its displacement is taken on). Spot and a copy 5% wider, both with the
// automatic strokes.
TEST_F(AutomaticBake, MorphTargetsOnASimplifiedPolycubeAreCarriedToo) {
  bakeAtTheIssuesSettings(kMeshes / "spot.obj");
  ASSERT_TRUE(cubist::hasUnsimplified(cubist::parsePolycube(bytesOf(dir_ / "out.polycube.json"), "out.polycube.json")));
  cubist::TriangleMesh wide = cubist::loadMesh(kMeshes / "spot.obj").mesh;
  for (glm::dvec3& p : wide.positions) p.x *= 1.05;
  cubist::test::writeOff((dir_ / "spot-wide.off").string(), wide);
  const std::string polycube = (dir_ / "out.polycube.json").string(), strokes = (dir_ / "out.strokes.json").string();
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "spot.obj").string(), "--polycube", polycube,
                                  "--strokes", strokes, "--mesh", (dir_ / "spot-wide.off").string(), "--strokes",
                                  strokes, "-o", (dir_ / "morph.cubist").string(), "--report",
                                  (dir_ / "morph.json").string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  std::ifstream in(dir_ / "morph.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  EXPECT_TRUE(r["polycube"].contains("map_made_on_unsimplified"));
  EXPECT_GT(r["polycube_map"]["filled_vertices"].get<int>(), 0);
  ASSERT_EQ(r["morph_targets"].size(), 1u);
  const auto& target = r["morph_targets"][0]["polycube_map"];
  EXPECT_EQ(target["grid_vertices"], r["polycube_map"]["grid_vertices"]);
  EXPECT_EQ(target["flipped_elements"], 0);
  EXPECT_LT(target["hausdorff"].get<double>(), 0.006);  // measured 0.0031
}

// The simplification comes after the thin parts' columns, and the map (with the tail's stroke)
// is made on the polycube before it, so simplifying never costs the cow's tail its column: the
// written polycube keeps it, and its "unsimplified" cells give back the unsimplified polycube.
// (When the map was made on the simplified polycube itself, the tail's stroke no longer cut M
// and P alike there, and the simplification had to be dropped to keep the column.)
TEST_F(AutomaticBake, ASimplifiedCowKeepsItsTailsColumn) {
  fs::remove(dir_ / "out.polycube.json");
  fs::remove(dir_ / "out.strokes.json");
  // At one face per square (--max-corners 0): the cow's split-2 polycube loses a leg in the map,
  // so its bake keeps this one, which --polycube-only (no map) cannot know.
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "cow.off").string(), "--max-corners", "0",
                                  "--polycube-only", "-o", (dir_ / "out.cubist").string(), "--report",
                                  (dir_ / "report.json").string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_EQ(result.output.find("without their columns"), std::string::npos) << result.output;
  std::ifstream in(dir_ / "report.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  EXPECT_EQ(r["polycube"]["thin_parts_separated"], 1);
  EXPECT_GT(r["polycube"]["simplification"]["offered"][0]["cells_changed"].get<int>(), 0);
  const cubist::Polycube simplified = cubist::parsePolycube(bytesOf(dir_ / "out.polycube.json"), "simplified");
  ASSERT_TRUE(cubist::hasUnsimplified(simplified));
  EXPECT_EQ(cubist::unsimplifiedPolycube(simplified).cells, unsimplifiedCells(kMeshes / "cow.off"));
}

// At 490 squares the cow's tail gets its column, but that map folds all over (angle 22, measured);
// the bake without the column (flip-free, the tail bare) is made too, and kept with the files
// it used, and the report says what both gave.
TEST_F(AutomaticBake, AFoldedMapWithAThinPartsColumnIsComparedWithOneWithout) {
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "cow.off").string(), "--base-faces", "490",
                                  "-o", (dir_ / "out.cubist").string(), "--report", (dir_ / "report.json").string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("baking without them to compare"), std::string::npos) << result.output;
  std::ifstream in(dir_ / "report.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  const nlohmann::json& compared = r["polycube"]["thin_part_columns_compared"];
  EXPECT_GT(compared["with"]["flipped_elements"].get<int>(), compared["without"]["flipped_elements"].get<int>());
  EXPECT_EQ(r["polycube"]["thin_parts_separated"], 0);
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], compared["without"]["flipped_elements"]);
  EXPECT_TRUE(nlohmann::json::parse(bytesOf(dir_ / "out.strokes.json"))["strokes"].empty());
}

// The knight at the issue's settings: its spike tips, which the smoothed grid spans as chords
// (0.0162 of the diagonal without the capture), captured to within the issue's 0.006. Nearly
// every grid triangle has its corners on one or two of the knight's large triangles, so the
// flips in M's unfolding are measured over them: 160 after the untangling, the grid crumpled
// along the knife-edge creases, which the chord test counts once. Opening them on M takes the
// chord test's count 1 -> 2; laid out again in charts of M, 2 -> 0, so the untangling on M is
// kept: flip-free with 12 left on M (measured; Hausdorff 0.0053). Without the charts the bound
// keeps the untangling on M from raising the chord test's count, and one fold stays.
TEST_F(AutomaticBake, KnightsTipsAreCapturedAndItsCreasesUntangledWithinTheIssuesNumbers) {
  // The voxelisation's own map, which a simplified bake carries (its untangling has little left).
  const nlohmann::json r = bakeAtTheIssuesSettings(kMeshes / "knight-small.off", {"--simplify-tolerance", "0"});
  EXPECT_EQ(r["polycube_map"]["capture_skipped"], false);
  EXPECT_GT(r["polycube_map"]["captured_points"].get<int>(), 10);
  EXPECT_LT(r["polycube_map"]["hausdorff"].get<double>(), 0.006);
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  EXPECT_LT(r["polycube_map"]["angle_distortion"].get<double>(), 1.15);
  EXPECT_LT(r["polycube_map"]["area_distortion"].get<double>(), 1.25);
  EXPECT_GT(r["polycube_map"]["elements_unfolded_measured"].get<int>(), r["polycube_map"]["elements"].get<int>() * 9 / 10);
  EXPECT_GT(r["polycube_map"]["untangle_on_surface_before"].get<int>(), 100);
  EXPECT_EQ(r["polycube_map"]["untangle_on_surface_kept"], true);
  EXPECT_GE(r["polycube_map"]["untangle_on_surface_charts_kept"].get<int>(), 1);
  EXPECT_LT(r["polycube_map"]["flipped_elements_unfolded"].get<int>(), 30);

  const nlohmann::json without =
      bakeAtTheIssuesSettings(kMeshes / "knight-small.off", {"--simplify-tolerance", "0", "--no-chart-repair"});
  EXPECT_EQ(without["polycube_map"]["untangle_on_surface_kept"], false);
  EXPECT_GT(without["polycube_map"]["flipped_elements_unfolded"].get<int>(), 100);
  EXPECT_EQ(without["polycube_map"]["flipped_elements"], 1);
}

// The armadillo at the issue's settings: the corners captured at its claw tips leave image
// quads stretched over the gaps between the claws (S_n -> M 0.0066 with M's samples alone);
// the image's own far samples pull corners of those quads onto M, to within the issue's 0.006
// (measured 0.0056, flip-free).
TEST_F(AutomaticBake, ArmadillosClawGapsAreCapturedWithinTheIssuesDistance) {
  const nlohmann::json r = bakeAtTheIssuesSettings(kMeshes / "armadillo.obj");
  EXPECT_GT(r["polycube_map"]["captured_image_points"].get<int>(), 10);
  EXPECT_LT(r["polycube_map"]["hausdorff"].get<double>(), 0.006);
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  EXPECT_LT(r["polycube_map"]["angle_distortion"].get<double>(), 1.15);
  EXPECT_LT(r["polycube_map"]["area_distortion"].get<double>(), 1.25);
}

TEST_F(AutomaticBake, NoRelaxTurnsTheRelaxationOff) {
  const auto r = bake(kMeshes / "3holes.off", {"--no-relax"});
  EXPECT_EQ(r["polycube_map"]["relaxed"], false);
  EXPECT_EQ(r["polycube_map"]["relaxation_iterations"], 0);
}

// The files a person looks at are written from the kept bake and never decide it: the cow at
// 490 squares, whose thin part's column folds the map so that the bake without it is made and
// compared, writes the same asset with --debug-dir and every --export-* as without them.
TEST_F(AutomaticBake, DebugAndExportFilesNeverChangeTheAsset) {
  const std::vector<std::string> common = {CUBIST_BAKE_EXE, "--mesh", (kMeshes / "cow.off").string(), "--base-faces",
                                           "490", "--report", (dir_ / "report.json").string()};
  std::vector<std::string> plain = common;
  plain.insert(plain.end(), {"-o", (dir_ / "plain.cubist").string()});
  const auto first = runProcess(plain);
  ASSERT_EQ(first.exitCode, 0) << first.output;
  const std::string plainReport = bytesOf(dir_ / "report.json");
  fs::create_directories(dir_ / "debug");
  std::vector<std::string> extras = common;
  extras.insert(extras.end(), {"-o", (dir_ / "extras.cubist").string(), "--debug-dir", (dir_ / "debug").string(),
                               "--export-grid", (dir_ / "sn.obj").string(), "--export-base", (dir_ / "s0.obj").string(),
                               "--export-dense", (dir_ / "dense.obj").string(), "--export-textures",
                               (dir_ / "textures").string()});
  const auto second = runProcess(extras);
  ASSERT_EQ(second.exitCode, 0) << second.output;
  const nlohmann::json r = nlohmann::json::parse(bytesOf(dir_ / "report.json"));
  EXPECT_TRUE(r["polycube"].contains("thin_part_columns_compared")) << "the comparison this test is about did not run";
  EXPECT_TRUE(bytesOf(dir_ / "plain.cubist") == bytesOf(dir_ / "extras.cubist"))
      << "the asset depends on --debug-dir or an --export-* flag";
  EXPECT_TRUE(bytesOf(dir_ / "plain.polycube.json") == bytesOf(dir_ / "extras.polycube.json"));
  EXPECT_TRUE(bytesOf(dir_ / "plain.strokes.json") == bytesOf(dir_ / "extras.strokes.json"));
  for (const char* written : {"debug/mesh.obj", "debug/grid-sn.cubist", "debug/segmentation-mesh.ply", "sn.obj", "s0.obj",
                              "dense.obj", "textures/displacement.exr"})
    EXPECT_TRUE(fs::exists(dir_ / written)) << written;
  EXPECT_EQ(nlohmann::json::parse(plainReport)["polycube_map"], r["polycube_map"]);
}

TEST_F(AutomaticBake, RotatedBunnyGetsAPolycubeOnItsPrincipalAxes) {
  // bunny-small turned 30 degrees about z, then 20 about x: no longer axis-aligned.
  cubist::TriangleMesh bunny;
  {
    std::ifstream in(kMeshes / "bunny-small.off");
    std::string header;
    std::size_t vertices = 0, faces = 0, edges = 0;
    in >> header >> vertices >> faces >> edges;
    const double a = 30.0 * 3.14159265358979 / 180.0, b = 20.0 * 3.14159265358979 / 180.0;
    for (std::size_t v = 0; v < vertices; ++v) {
      double x, y, z;
      in >> x >> y >> z;
      const double x1 = x * std::cos(a) - y * std::sin(a), y1 = x * std::sin(a) + y * std::cos(a);
      bunny.positions.push_back({x1, y1 * std::cos(b) - z * std::sin(b), y1 * std::sin(b) + z * std::cos(b)});
    }
    for (std::size_t f = 0; f < faces; ++f) {
      std::size_t n;
      std::array<uint32_t, 3> t;
      in >> n >> t[0] >> t[1] >> t[2];
      bunny.triangles.push_back(t);
    }
  }
  cubist::test::writeOff((dir_ / "bunny-turned.off").string(), bunny);
  const auto r = bake(dir_ / "bunny-turned.off", {"--align", "pca"});
  EXPECT_EQ(r["polycube"]["align"], "pca");
  EXPECT_EQ(r["polycube"]["genus"], 0);
  // Measured 0 flips with the relaxation (36 before it; 219 with --align none).
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  const auto polycube = nlohmann::json::parse(bytesOf(dir_ / "out.polycube.json"));
  ASSERT_TRUE(polycube.contains("rotation"));
  // Its first axis (a column) is the turned bunny's longest direction, not a world axis.
  const double x0 = polycube["rotation"][0][0], x1 = polycube["rotation"][1][0], x2 = polycube["rotation"][2][0];
  EXPECT_LT(std::max({std::abs(x0), std::abs(x1), std::abs(x2)}), 0.99);
}

TEST_F(AutomaticBake, PolycubeOnlyWritesTheInputsAndNoAsset) {
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "3holes.off").string(), "--base-faces", "200",
                                  "--polycube-only", "-o", (dir_ / "out.cubist").string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_FALSE(fs::exists(dir_ / "out.cubist"));
  const auto polycube = nlohmann::json::parse(bytesOf(dir_ / "out.polycube.json"));
  EXPECT_EQ(polycube["format"], "cubist-polycube");
  EXPECT_GT(polycube["cells"].size(), 20u);
  const auto strokes = nlohmann::json::parse(bytesOf(dir_ / "out.strokes.json"));
  EXPECT_EQ(strokes["control_points"].size(), 2u);  // genus 3 needs them
}

TEST_F(AutomaticBake, AnEarlierPolycubeBesideTheAssetIsNotOverwritten) {
  std::ofstream(dir_ / "out.polycube.json") << "{\"edited\": true}";
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "3holes.off").string(), "-o",
                                  (dir_ / "out.cubist").string()});
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("out.polycube.json exists; bake with it (--polycube"), std::string::npos) << result.output;
  EXPECT_EQ(bytesOf(dir_ / "out.polycube.json"), "{\"edited\": true}");
  EXPECT_FALSE(fs::exists(dir_ / "out.cubist"));
  EXPECT_FALSE(fs::exists(dir_ / "out.strokes.json"));
}

TEST_F(AutomaticBake, StrokesWithoutTheirPolycubeAreRefused) {
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "bunny-small.off").string(), "--strokes",
                                  (fs::path(CUBIST_CONTENT_DIR) / "bunny-small.strokes.json").string(), "-o",
                                  (dir_ / "out.cubist").string()});
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("--strokes needs the --polycube"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir_ / "out.cubist"));
  EXPECT_FALSE(fs::exists(dir_ / "out.polycube.json"));
}

// The corner budget (--max-corners, default 90) at the default 500 base faces: 3holes's
// voxelisation has 48 corners at 176 squares (the genus needs cells finer than 125 squares ask
// for), so its base mesh is that polycube split 2 x 2 (704 faces, 48 irregular vertices, 70% of
// the patches Regular, against 24% at one face per square on bunny-small and spot).
// Its map is within the map issue's numbers (measured 1.024 / 1.022 / 0.0010 at 4 levels), so
// it is kept, and the polycube.json it writes, base_split 2, re-bakes to the same asset.
TEST_F(AutomaticBake, TheCornerBudgetGivesFewIrregularVerticesAndMostlyRegularPatches) {
  const auto r = bakeAtTheIssuesSettings(kMeshes / "3holes.off", {"--levels", "4"});
  const auto& base = r["base_mesh"];
  std::printf("3holes: split %d, %d faces, %d irregular, Regular share %.3f, angle %.4f area %.4f hausdorff %.5f\n",
              r["polycube"]["base_split"].get<int>(), base["faces"].get<int>(), base["irregular_vertices"].get<int>(),
              base["regular_share"].get<double>(), r["polycube_map"]["angle_distortion"].get<double>(),
              r["polycube_map"]["area_distortion"].get<double>(), r["polycube_map"]["hausdorff"].get<double>());
  EXPECT_GT(r["polycube"]["base_split"].get<int>(), 1);
  EXPECT_EQ(r["polycube"]["max_corners"], 90);
  EXPECT_LE(r["polycube"]["corners"].get<int>(), 90);
  EXPECT_GT(base["faces"].get<int>(), 500 / 1.5);
  EXPECT_LT(base["faces"].get<int>(), 500 * 1.5);
  EXPECT_LE(base["irregular_vertices"].get<int>(), 90);
  EXPECT_GE(base["regular_share"].get<double>(), 0.5);
  EXPECT_EQ(base["regular_patches"].get<int>() + base["gregory_patches"].get<int>(), base["faces"].get<int>());
  EXPECT_FALSE(r["polycube"].contains("split_compared"));
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  EXPECT_LE(r["polycube_map"]["angle_distortion"].get<double>(), 1.10);
  EXPECT_LE(r["polycube_map"]["area_distortion"].get<double>(), 1.15);
  EXPECT_LE(r["polycube_map"]["hausdorff"].get<double>(), 0.004);
  EXPECT_EQ(cubist::parsePolycube(bytesOf(dir_ / "out.polycube.json"), "written").baseSplit,
            r["polycube"]["base_split"].get<int>());
  fs::rename(dir_ / "out.cubist", dir_ / "first.cubist");
  const auto again = runProcess({CUBIST_BAKE_EXE, "--mesh", (kMeshes / "3holes.off").string(), "--polycube",
                                 (dir_ / "out.polycube.json").string(), "--strokes", (dir_ / "out.strokes.json").string(),
                                 "--levels", "4", "-o", (dir_ / "second.cubist").string()});
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_TRUE(bytesOf(dir_ / "first.cubist") == bytesOf(dir_ / "second.cubist"))
      << "the re-bake from the written polycube and strokes differs";
}

// Where the coarse polycube's map misses the map issue's numbers (bunny-small split 2 x 2:
// angle 1.212 at 4 levels), the bake at one base face per square is made and kept: the same
// asset as with the budget off, and report.json says what the coarse map missed.
TEST_F(AutomaticBake, ACoarseMapOutsideTheNumbersFallsBackToOneFacePerSquare) {
  const auto r = bakeAtTheIssuesSettings(kMeshes / "bunny-small.off", {"--levels", "4"});
  ASSERT_TRUE(r["polycube"].contains("split_compared"));
  const auto& compared = r["polycube"]["split_compared"];
  EXPECT_GT(compared["base_split"].get<int>(), 1);
  EXPECT_NE(compared["missed"].get<std::string>(), "");
  EXPECT_EQ(compared["kept"], "one face per square");
  EXPECT_EQ(r["polycube"]["base_split"], 1);
  EXPECT_EQ(r["polycube_map"]["flipped_elements"], 0);
  const std::string written = bytesOf(dir_ / "out.polycube.json");
  const auto off = bakeAtTheIssuesSettings(kMeshes / "bunny-small.off", {"--levels", "4", "--max-corners", "0"});
  EXPECT_EQ(off["polycube"]["base_split"], 1);
  EXPECT_EQ(off["polycube"]["splits_considered"].size(), 1u);
  EXPECT_EQ(bytesOf(dir_ / "out.polycube.json"), written) << "the fallback's polycube is not the one without the budget";
  EXPECT_EQ(off["polycube_map"], r["polycube_map"]) << "the fallback's map is not the one without the budget";
  EXPECT_EQ(compared["one_face_per_square"]["angle_distortion"], off["polycube_map"]["angle_distortion"]);
}

}  // namespace
