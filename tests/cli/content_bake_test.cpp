// The content models as tools/bench bakes them: the armadillo's strokes ask for the stretched
// disc maps they were placed for and a relaxation with the barrier, and its map and dense
// surface then stay within the paper's armadillo row (Garcia et al. 2013, Table 2: angle 1.16,
// area 1.18, 0.0054 of the diagonal), flip-free.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>

#include "run_process.h"

namespace fs = std::filesystem;
using cubist::test::runProcess;

namespace {

const fs::path kContent = fs::path(CUBIST_CONTENT_DIR);

// A fresh folder for one test's bakes.
fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / "content" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// cubist-bake with `args`, writing its asset and report.json into `dir`; the report, or null
// (and a test failure) when the bake fails.
nlohmann::json bake(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), CUBIST_BAKE_EXE);
  args.insert(args.end(), {"-o", (dir / "out.cubist").string(), "--report", (dir / "report.json").string()});
  const auto result = runProcess(args);
  EXPECT_EQ(result.exitCode, 0) << result.output;
  if (result.exitCode != 0) return nullptr;
  std::ifstream in(dir / "report.json");
  return nlohmann::json::parse(in);
}

TEST(ContentBake, ArmadilloIsFlipFreeAndWithinThePapersRow) {
  const nlohmann::json r =
      bake(freshDir("armadillo"), {"--mesh", (kContent / "meshes" / "armadillo.obj").string(), "--polycube",
                                   (kContent / "armadillo.polycube.json").string(), "--strokes",
                                   (kContent / "armadillo.strokes.json").string(), "--levels", "5"});
  ASSERT_FALSE(r.is_null());
  EXPECT_EQ(r["strokes"]["stretch"], 9);
  const auto& map = r["polycube_map"];
  EXPECT_EQ(map["relaxed"], true);
  EXPECT_EQ(map["relax_injective"], true);
  EXPECT_EQ(map["flipped_elements"], 0);
  // Measured 2026-12-17: angle 1.081, area 1.054, map 0.0048, dense surface 0.0048. Not
  // relaxed: 1.394, 1.184, 0.0043, 0.0049; relaxed without the barrier: 22 folds.
  EXPECT_LT(map["hausdorff"].get<double>(), 0.0054);
  EXPECT_LT(map["area_distortion"].get<double>(), 1.10);
  EXPECT_LT(map["angle_distortion"].get<double>(), 1.12);
  const auto& displacement = r["displacement"];
  EXPECT_LT(displacement["hausdorff"].get<double>(), 0.0054);
  EXPECT_EQ(displacement["dense_open_edges"], 0);
}

// The Stanford bunny's polycube is the automatic one at 800 squares; its strokes.json gives two
// ear loops, asks for the lattice vertices as samples beside them, and for the barrier's
// relaxation 0.92 of the way from an isometry to a conformal map: within the paper's bunny row
// (Table 2: angle 1.01, area 1.13, Hausdorff 0.0072) on every number, flip-free.
TEST(ContentBake, StanfordBunnyMeetsThePapersBunnyRow) {
  const nlohmann::json r = bake(freshDir("stanford-bunny"),
                                {"--mesh", (kContent / "meshes" / "stanford-bunny.obj").string(), "--fill-holes",
                                 "--polycube", (kContent / "stanford-bunny.polycube.json").string(), "--strokes",
                                 (kContent / "stanford-bunny.strokes.json").string(), "--levels", "5"});
  ASSERT_FALSE(r.is_null());
  EXPECT_EQ(r["strokes"]["lattice_samples"], true);
  const auto& map = r["polycube_map"];
  EXPECT_EQ(map["relaxed"], true);
  EXPECT_EQ(map["relax_conformal"], 0.92);
  EXPECT_EQ(map["relax_injective"], true);
  EXPECT_GT(map["lattice_samples_kept"].get<int>(), 100);
  EXPECT_EQ(map["flipped_elements"], 0);
  // Measured 2026-12-19: angle 1.0076, area 1.1191, map 0.0019, dense surface 0.0019. The
  // bunny-small polycube (200 squares) and five loops it had before: 1.032, 1.116, 0.0024; this
  // polycube with those loops' polycube side re-placed: 1.014, 1.125 (at 0.9); with no strokes: 1.0081,
  // 1.1255 (at 0.91).
  EXPECT_LT(map["area_distortion"].get<double>(), 1.13);
  EXPECT_LT(map["angle_distortion"].get<double>(), 1.01);
  EXPECT_LT(map["hausdorff"].get<double>(), 0.0072);
  const auto& displacement = r["displacement"];
  EXPECT_LT(displacement["hausdorff"].get<double>(), 0.0072);
  EXPECT_EQ(displacement["dense_open_edges"], 0);
}

// The bunny's ear loops alone, without the lattice beside them, leave a map folded all over
// (the body one patch with two holes, cut by paths between the loops' samples): the untangling
// leaves it as it is instead of working on it for minutes a pass, and cubist-bake says so.
TEST(ContentBake, AMapFoldedAllOverIsReportedNotUntangled) {
  const fs::path dir = freshDir("ears-only");
  nlohmann::json strokes;
  std::ifstream(kContent / "stanford-bunny.strokes.json") >> strokes;
  strokes.erase("lattice_samples");
  std::ofstream(dir / "ears.strokes.json") << strokes.dump(1);
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", (kContent / "meshes" / "stanford-bunny.obj").string(),
                                  "--fill-holes", "--polycube", (kContent / "stanford-bunny.polycube.json").string(),
                                  "--strokes", (dir / "ears.strokes.json").string(), "--levels", "5", "-o",
                                  (dir / "out.cubist").string(), "--report", (dir / "report.json").string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("ears.strokes.json: the map folds"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("too many to untangle"), std::string::npos) << result.output;
  std::ifstream in(dir / "report.json");
  const nlohmann::json map = nlohmann::json::parse(in)["polycube_map"];
  EXPECT_EQ(map["untangle_skipped"], true);
  EXPECT_GT(map["flipped_elements"].get<int>(), 3000);  // measured 328,039
}

}  // namespace
