// The content models as tools/bench bakes them, at the one set of defaults: on a hand-made
// polycube the stretched disc maps and the barrier's relaxation, on an automatic one the
// lattice samples and the plain relaxation. The armadillo's map and dense surface stay within
// the paper's armadillo row (Garcia et al. 2013, Table 2: angle 1.16, area 1.18, 0.0054 of the
// diagonal), flip-free.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>

#include "bake_process.h"
#include "gltf_validator.h"

namespace fs = std::filesystem;
using cubist::test::bakeReport;
using cubist::test::runProcess;

namespace {

const fs::path kContent = fs::path(CUBIST_CONTENT_DIR);

fs::path freshDir(const std::string& name) { return cubist::test::freshTestDir("content", name); }

TEST(ContentBake, ArmadilloIsFlipFreeAndWithinThePapersRow) {
  const nlohmann::json r =
      bakeReport(freshDir("armadillo"), {"--mesh", (kContent / "meshes" / "armadillo.obj").string(), "--polycube",
                                   (kContent / "armadillo.polycube.json").string(), "--strokes",
                                   (kContent / "armadillo.strokes.json").string(), "--levels", "5"});
  ASSERT_FALSE(r.is_null());
  EXPECT_TRUE(r["strokes"]["ignored_settings"].empty());
  const auto& map = r["polycube_map"];
  EXPECT_EQ(map["relaxed"], true);
  EXPECT_EQ(map["relax_injective"], true);
  EXPECT_EQ(map["stretch_iterations"], 4);
  EXPECT_EQ(map["lattice_samples"], false);
  EXPECT_EQ(map["flipped_elements"], 0);
  // Measured 2026-12-23: angle 1.069, area 1.056, map 0.0045, dense surface 0.0051. Relaxed
  // without the barrier and the stretch: 14 folds; with the barrier alone: 3 folds, 0.0147.
  EXPECT_LT(map["hausdorff"].get<double>(), 0.0054);
  EXPECT_LT(map["area_distortion"].get<double>(), 1.10);
  EXPECT_LT(map["angle_distortion"].get<double>(), 1.12);
  const auto& displacement = r["displacement"];
  EXPECT_LT(displacement["hausdorff"].get<double>(), 0.0054);
  EXPECT_EQ(displacement["dense_open_edges"], 0);
}

// The Stanford bunny's polycube is the automatic one at 800 squares (its polycube.json says so),
// its strokes.json two ear loops: the lattice vertices are samples beside them, paired along
// their normals, and the map relaxed without the barrier. Within the paper's bunny row (Table 2:
// angle 1.01, area 1.13, Hausdorff 0.0072) on area and distance, flip-free; its angle (1.034)
// is over the row's since the per-file relaxation settings went (1.008 with the barrier at
// conformal blend 0.92): docs/benchmarks.md, "Before and after the settings move".
TEST(ContentBake, StanfordBunnyIsFlipFreeWithinThePapersAreaAndDistance) {
  const nlohmann::json r = bakeReport(freshDir("stanford-bunny"),
                                {"--mesh", (kContent / "meshes" / "stanford-bunny.obj").string(), "--fill-holes",
                                 "--polycube", (kContent / "stanford-bunny.polycube.json").string(), "--strokes",
                                 (kContent / "stanford-bunny.strokes.json").string(), "--levels", "5"});
  ASSERT_FALSE(r.is_null());
  const auto& map = r["polycube_map"];
  EXPECT_EQ(map["lattice_samples"], true);
  EXPECT_EQ(map["lattice_pairing"], "normal");
  EXPECT_EQ(map["relaxed"], true);
  EXPECT_EQ(map["relax_injective"], false);
  EXPECT_GT(map["lattice_samples_kept"].get<int>(), 100);
  EXPECT_EQ(map["flipped_elements"], 0);
  // Measured 2026-12-23: angle 1.034, area 1.041, map 0.0017, dense surface 0.0013.
  EXPECT_LT(map["area_distortion"].get<double>(), 1.13);
  EXPECT_LT(map["angle_distortion"].get<double>(), 1.04);
  EXPECT_LT(map["hausdorff"].get<double>(), 0.0072);
  const auto& displacement = r["displacement"];
  EXPECT_LT(displacement["hausdorff"].get<double>(), 0.0072);
  EXPECT_EQ(displacement["dense_open_edges"], 0);
}

// strokes.json carries strokes only: an older file's map settings are read past with one
// warning each (on stderr and in report.json), and the bake is the one without them.
TEST(ContentBake, OldSettingsInStrokesJsonAreIgnoredWithAWarning) {
  const fs::path dir = freshDir("old-settings");
  nlohmann::json strokes;
  std::ifstream(kContent / "bunny-small.strokes.json") >> strokes;
  strokes["stretch"] = 9;
  strokes["relax"] = false;
  std::ofstream(dir / "old.strokes.json") << strokes.dump(1);
  const auto bakeWith = [&](const fs::path& strokesFile) {
    return bakeReport(dir, {"--mesh", (kContent / "meshes" / "bunny-small.off").string(), "--polycube",
                      (kContent / "bunny-small.polycube.json").string(), "--strokes", strokesFile.string(),
                      "--levels", "3"});
  };
  const nlohmann::json old = bakeWith(dir / "old.strokes.json");
  const nlohmann::json current = bakeWith(kContent / "bunny-small.strokes.json");
  ASSERT_FALSE(old.is_null());
  ASSERT_FALSE(current.is_null());
  EXPECT_EQ(old["strokes"]["ignored_settings"], (nlohmann::json{"relax", "stretch"}));
  ASSERT_EQ(old["warnings"].size(), 2u);
  EXPECT_NE(old["warnings"][0].get<std::string>().find(
                "old.strokes.json: \"relax\" ignored; settings are no longer read from strokes.json"),
            std::string::npos)
      << old["warnings"];
  EXPECT_TRUE(current["warnings"].empty());
  EXPECT_EQ(old["polycube_map"], current["polycube_map"]);
}

// Debug and export files never change a content bake's asset (the zero-input case, where a
// comparison of two bakes runs, is in auto_bake_test).
TEST(ContentBake, DebugAndExportFilesNeverChangeTheAsset) {
  const fs::path dir = freshDir("extras");
  const std::vector<std::string> inputs = {"--mesh", (kContent / "meshes" / "bunny-small.off").string(), "--polycube",
                                           (kContent / "bunny-small.polycube.json").string(), "--strokes",
                                           (kContent / "bunny-small.strokes.json").string(), "--levels", "3"};
  ASSERT_FALSE(bakeReport(dir, inputs).is_null());
  fs::rename(dir / "out.cubist", dir / "plain.cubist");
  std::vector<std::string> extras = inputs;
  extras.insert(extras.end(), {"--debug-dir", (dir / "debug").string(), "--export-grid", (dir / "sn.obj").string(),
                               "--export-base", (dir / "s0.obj").string(), "--export-dense", (dir / "dense.gltf").string(),
                               "--export-textures", (dir / "textures").string()});
  ASSERT_FALSE(bakeReport(dir, extras).is_null());
  const auto bytes = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_TRUE(bytes(dir / "plain.cubist") == bytes(dir / "out.cubist"));
  for (const char* written : {"debug/grid-sn.cubist", "debug/strokes-mesh.obj", "sn.obj", "s0.obj", "dense.gltf",
                              "textures/displacement.exr"})
    EXPECT_TRUE(fs::exists(dir / written)) << written;
  cubist::test::expectValidGltf(dir / "dense.gltf");
}

}  // namespace
