// cubist-bake --kitbash on the content example (spot with bunny-small's ears): the asset and the
// combined mesh, polycube and strokes it writes; the map against its parts' own; the seam; a
// re-bake from the written files; and bad recipes refused with nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubist/baker/input/mesh_input.h"
#include "bake_process.h"

namespace fs = std::filesystem;
using cubist::test::runProcess;

namespace {

const fs::path kContent = fs::path(CUBIST_CONTENT_DIR);

fs::path freshDir(const std::string& name) { return cubist::test::freshTestDir("kitbash", name); }
std::string bytes(const fs::path& path) { return cubist::test::fileBytes(path); }

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The example as the CubistKitbashAsset fixture bakes it (levels 4; the demo bakes it at the
// default 5): test-output/kitbash.cubist with kitbash.obj, .polycube.json and .strokes.json.
TEST(KitbashBake, TheContentExampleBakesAndRebakesTheSame) {
  const fs::path out = fs::path(CUBIST_TEST_OUTPUT_DIR);
  ASSERT_TRUE(fs::exists(out / "kitbash.cubist")) << "the CubistKitbashAsset fixture makes it";
  for (const char* written : {"kitbash.obj", "kitbash.polycube.json", "kitbash.strokes.json", "kitbash.report.json"})
    EXPECT_TRUE(fs::exists(out / written)) << written;
  const nlohmann::json report = nlohmann::json::parse(bytes(out / "kitbash.report.json"));
  const nlohmann::json& kit = report["kitbash"];

  // M' is closed, manifold, one piece (loadMesh refuses anything else) and of P's genus.
  const cubist::LoadedMesh mesh = cubist::loadMesh(out / "kitbash.obj");
  EXPECT_EQ(mesh.report.genus, 0);
  EXPECT_EQ(kit["genus"], 0);
  EXPECT_EQ(report["mesh"]["genus"], 0);
  EXPECT_EQ(mesh.mesh.positions.size(), kit["mesh_vertices"].get<std::size_t>());

  // The map of the whole against its parts' own maps.
  const nlohmann::json& map = report["polycube_map"];
  double worstAngle = 0.0, worstArea = 0.0;
  for (const nlohmann::json& part : kit["parts"]) {
    worstAngle = std::max(worstAngle, part["map"]["angle_distortion"].get<double>());
    worstArea = std::max(worstArea, part["map"]["area_distortion"].get<double>());
    EXPECT_GT(part["seam_vertices"].get<int>(), 0) << part.dump();
  }
  EXPECT_EQ(map["flipped_elements"], 0);
  EXPECT_LE(map["angle_distortion"].get<double>(), 1.1 * worstAngle) << map.dump() << kit["parts"].dump();
  EXPECT_LE(map["area_distortion"].get<double>(), 1.1 * worstArea) << map.dump() << kit["parts"].dump();

  // The seam: shared vertices (M' is one welded surface) and no crease sharper than near it.
  EXPECT_GT(kit["seam_vertices"].get<int>(), 0);
  EXPECT_GE(kit["seam_strokes"].get<int>(), 1);
  EXPECT_LE(kit["seam_crease_degrees"]["across_seam"].get<double>(),
            kit["seam_crease_degrees"]["within_8_rings"].get<double>());

  // The written files are an ordinary bake input, which gives the same asset byte for byte.
  const fs::path dir = freshDir("rebake");
  const auto again = runProcess({CUBIST_BAKE_EXE, "--mesh", (out / "kitbash.obj").string(), "--polycube",
                                 (out / "kitbash.polycube.json").string(), "--strokes",
                                 (out / "kitbash.strokes.json").string(), "-o", (dir / "again.cubist").string(),
                                 "--levels", "4"});
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_TRUE(bytes(out / "kitbash.cubist") == bytes(dir / "again.cubist"));
}

// A recipe beside its test folder that points at the content by absolute paths.
fs::path writeRecipe(const fs::path& dir, const std::string& ears) {
  const fs::path path = dir / "bad.kitbash.json";
  std::ofstream(path) << R"({"format": "cubist-kitbash", "version": 1, "parts": [
    {"name": "spot", "mesh": ")" << (kContent / "meshes/spot.obj").string() << R"(", "polycube": ")"
                      << (kContent / "spot.polycube.json").string() << R"(", "cells": "all"},
    {"name": "ears", "mesh": ")" << (kContent / "meshes/bunny-small.off").string() << R"(", "polycube": ")"
                      << (kContent / "bunny-small.polycube.json").string() << R"(", )" << ears << "}]}";
  return path;
}

TEST(KitbashBake, BadRecipesAreRefusedWithNothingWritten) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"("boxes": [[[0, 6, 0], [7, 7, 5]]], "translation": [2, 7, 0])", "overlaps part 'spot' cell"},
      {R"("cells": [])", "keeps no cells"},
      {R"("cells": [[1, 6, 2]], "rotation": [[1, 0, 0], [0, 0, 1], [0, 1, 0]])", "is a reflection"},
      {R"("cells": [[1, 6, 2]], "scale": 2.5)", "'scale' 2.5 is not an integer"},
      {R"("cells": [[1, 6, 2], [0, 0, 0]])", "cell [0,0,0] is not in bunny-small.polycube.json"}};
  for (const auto& [ears, what] : cases) {
    const fs::path dir = freshDir("refused");
    const fs::path recipe = writeRecipe(dir, ears);
    const auto run = runProcess({CUBIST_BAKE_EXE, "--kitbash", recipe.string(), "-o", (dir / "kit.cubist").string(),
                                 "--report", (dir / "report.json").string()});
    EXPECT_EQ(run.exitCode, 1) << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
    EXPECT_NE(run.output.find("cubist-bake: error: " + recipe.string()), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("ears"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(what), std::string::npos) << run.output;
    EXPECT_EQ(filesIn(dir), std::vector<std::string>{"bad.kitbash.json"}) << ears;
  }
}

TEST(KitbashBake, KitbashTakesNoMeshOfItsOwn) {
  const fs::path dir = freshDir("flags");
  const auto run = runProcess({CUBIST_BAKE_EXE, "--kitbash", (kContent / "spot-bunny-ears.kitbash.json").string(),
                               "--polycube", (kContent / "spot.polycube.json").string(), "-o", (dir / "kit.cubist").string()});
  EXPECT_EQ(run.exitCode, 1) << run.output;
  EXPECT_NE(run.output.find("--kitbash takes its meshes"), std::string::npos) << run.output;
  EXPECT_TRUE(filesIn(dir).empty());
}

}  // namespace

namespace {

// The kit-bash never overwrites the mesh, polycube or strokes it would write: they may hold edits.
TEST(KitbashBake, ItsWrittenInputsAreNeverOverwritten) {
  const fs::path dir = freshDir("existing");
  std::ofstream(dir / "kit.strokes.json") << "edited";
  const auto run = runProcess({CUBIST_BAKE_EXE, "--kitbash", (kContent / "spot-bunny-ears.kitbash.json").string(), "-o",
                               (dir / "kit.cubist").string()});
  EXPECT_EQ(run.exitCode, 1) << run.output;
  EXPECT_NE(run.output.find("kit.strokes.json exists"), std::string::npos) << run.output;
  EXPECT_EQ(filesIn(dir), std::vector<std::string>{"kit.strokes.json"});
  EXPECT_EQ(bytes(dir / "kit.strokes.json"), "edited");
}

}  // namespace
