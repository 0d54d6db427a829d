// cubist-bake end to end: every bad input is refused with exit code 1, a one-line message
// that names the problem, and no output file left behind; good inputs write both outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>

#include <glm/geometric.hpp>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/mesh.h"
#include "run_process.h"

namespace fs = std::filesystem;
using cubist::test::runProcess;

namespace {

const fs::path kContent = CUBIST_CONTENT_DIR;
const fs::path kBunnyMesh = kContent / "meshes" / "bunny-small.off";
const fs::path kBunnyPolycube = kContent / "bunny-small.polycube.json";
const fs::path kBunnyStrokes = kContent / "bunny-small.strokes.json";

// A closed tetrahedron, counter-clockwise from outside, and matching one-cube polycube.
const char* kTetrahedron = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* kOneCube = R"({"format":"cubist-polycube","version":1,"cell_size":1.0,
  "origin":[0,0,0],"cells":[[0,0,0]]})";

class BakeCli : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(CUBIST_TEST_OUTPUT_DIR) / "cli" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  fs::path asset() const { return dir_ / "out.cubist"; }
  fs::path report() const { return dir_ / "report.json"; }

  cubist::test::ProcessResult bake(const fs::path& mesh, const fs::path& polycube,
                                   std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {CUBIST_BAKE_EXE, "--mesh", mesh.string(), "--polycube",
                                     polycube.string(), "-o", asset().string(), "--report",
                                     report().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runProcess(args);
  }

  // The contract for bad input: exit 1, one line naming the problem, nothing written.
  void expectRefused(const cubist::test::ProcessResult& result,
                     const std::vector<std::string>& phrases) const {
    EXPECT_EQ(result.exitCode, 1) << result.output;
    ASSERT_FALSE(result.output.empty());
    EXPECT_EQ(result.output.find('\n'), result.output.size() - 1)
        << "expected a one-line message, got:\n" << result.output;
    EXPECT_EQ(result.output.rfind("cubist-bake: error: ", 0), 0u) << result.output;
    for (const std::string& phrase : phrases)
      EXPECT_NE(result.output.find(phrase), std::string::npos)
          << "message lacks '" << phrase << "':\n" << result.output;
    EXPECT_FALSE(fs::exists(asset())) << "partial asset left behind";
    EXPECT_FALSE(fs::exists(report())) << "partial report left behind";
    for (const auto& entry : fs::directory_iterator(dir_))
      EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }

  // Only loads and checks the inputs: for repairs on meshes too small to map.
  cubist::test::ProcessResult check(const fs::path& mesh, const fs::path& polycube,
                                    std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {CUBIST_BAKE_EXE, "--mesh", mesh.string(), "--polycube",
                                     polycube.string(), "--check-inputs", "--report", report().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runProcess(args);
  }

  nlohmann::json readReport() const {
    std::ifstream in(report());
    return nlohmann::json::parse(in);
  }

  fs::path dir_;
};

TEST_F(BakeCli, BakesTheSampleAndWritesAReport) {
  const auto result = bake(kBunnyMesh, kBunnyPolycube, {"--strokes", kBunnyStrokes.string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  ASSERT_TRUE(fs::exists(asset()));
  const nlohmann::json r = readReport();
  EXPECT_EQ(r["format"], "cubist-report");
  EXPECT_EQ(r["mesh"]["genus"], 0);
  EXPECT_EQ(r["mesh"]["triangles"], 6966);
  EXPECT_EQ(r["polycube"]["genus"], 0);
  EXPECT_GT(r["base_mesh"]["faces"].get<int>(), 0);
  EXPECT_GT(r["strokes"]["strokes_in_file"].get<int>(), 0);
  EXPECT_FALSE(r["stages"].empty());
}

TEST_F(BakeCli, HelpListsTheOptions) {
  const auto result = runProcess({CUBIST_BAKE_EXE, "--help"});
  EXPECT_EQ(result.exitCode, 0);
  for (const char* flag : {"--mesh", "--polycube", "--strokes", "--report", "--fill-holes", "--largest-component",
                           "--repair", "--base-faces", "--levels", "--export-dense", "--help-all"})
    EXPECT_NE(result.output.find(flag), std::string::npos) << flag;
  // One line an option, and few enough to read: the build, diagnostic and developer ones wait for --help-all.
  std::size_t options = 0;
  std::istringstream lines(result.output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("  -", 0) == 0) ++options;
  EXPECT_LE(options, 24u) << result.output;
  for (const char* flag : {"--debug-dir", "--threads", "--cache-key", "--no-relax"})
    EXPECT_EQ(result.output.find(flag), std::string::npos) << flag << " is for --help-all";
  const auto all = runProcess({CUBIST_BAKE_EXE, "--help-all"});
  EXPECT_EQ(all.exitCode, 0);
  for (const char* flag : {"--debug-dir", "--threads", "--cache-key", "--no-heat-maps", "--export-grid",
                           "--export-textures", "--no-relax", "--simplify-tolerance"})
    EXPECT_NE(all.output.find(flag), std::string::npos) << flag;
}

TEST_F(BakeCli, DebugDirGetsViewableFiles) {
  const auto result = bake(kBunnyMesh, kBunnyPolycube,
                           {"--strokes", kBunnyStrokes.string(), "--debug-dir",
                            (dir_ / "debug").string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  for (const char* name : {"mesh.obj", "polycube-surface.obj", "strokes-mesh.obj",
                           "strokes-polycube.obj"})
    EXPECT_GT(fs::file_size(dir_ / "debug" / name), 0u) << name;
}

// --- mesh input -------------------------------------------------------------------------

TEST_F(BakeCli, MissingMeshFile) {
  expectRefused(bake(dir_ / "nope.off", write("p.json", kOneCube)), {"nope.off"});
}

TEST_F(BakeCli, EmptyMeshFile) {
  expectRefused(bake(write("empty.off", "OFF\n0 0 0\n"), write("p.json", kOneCube)),
                {"empty.off"});
}

TEST_F(BakeCli, NonFiniteCoordinates) {
  const std::string mesh = "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  expectRefused(bake(write("nan.obj", mesh), write("p.json", kOneCube)), {"nan.obj", "finite", "vertex 2"});
}

TEST_F(BakeCli, NonManifoldEdge) {
  // Three triangles share the edge 0-1.
  const std::string mesh =
      "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  expectRefused(bake(write("fan.off", mesh), write("p.json", kOneCube)),
                {"fan.off", "edge-manifold", "vertex"});
}

TEST_F(BakeCli, NonManifoldVertex) {
  // Two closed tetrahedra glued at one vertex (vertex 0).
  const std::string mesh =
      "OFF\n7 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n-1 0 0\n0 -1 0\n0 0 -1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
      "3 0 5 4\n3 0 4 6\n3 0 6 5\n3 4 5 6\n";
  expectRefused(bake(write("bowtie.off", mesh), write("p.json", kOneCube)),
                {"bowtie.off", "vertex-manifold", "vertex 0"});
}

TEST_F(BakeCli, NonOrientable) {
  // A Moebius strip of 6 triangles.
  const std::string mesh =
      "OFF\n6 6 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 1\n"
      "3 0 1 4\n3 0 4 3\n3 1 2 5\n3 1 5 4\n3 2 3 0\n3 2 0 5\n";
  expectRefused(bake(write("moebius.off", mesh), write("p.json", kOneCube)),
                {"moebius.off", "orientable"});
}

TEST_F(BakeCli, SeveralComponents) {
  const std::string mesh =
      "OFF\n8 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 0 0\n6 0 0\n5 1 0\n5 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n";
  expectRefused(bake(write("two.off", mesh), write("p.json", kOneCube)),
                {"two.off", "2", "component", "--largest-component"});
}

TEST_F(BakeCli, LargestComponentKeepsOne) {
  const std::string mesh =
      "OFF\n8 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 0 0\n6 0 0\n5 1 0\n5 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n";
  const auto result =
      check(write("two.off", mesh), write("p.json", kOneCube), {"--largest-component"});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_EQ(readReport()["mesh"]["components_dropped"], 1);
  EXPECT_FALSE(fs::exists(asset()));
}

TEST_F(BakeCli, OpenBoundary) {
  const std::string mesh = "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n";
  expectRefused(bake(write("open.off", mesh), write("p.json", kOneCube)),
                {"open.off", "1 boundary loop", "--fill-holes"});
}

TEST_F(BakeCli, FillHolesClosesTheStanfordBunny) {
  const auto result = check(kContent / "meshes" / "stanford-bunny.obj",
                            write("p.json", kOneCube), {"--fill-holes"});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const nlohmann::json r = readReport();
  EXPECT_EQ(r["mesh"]["holes_filled"], 5);
  EXPECT_EQ(r["mesh"]["unreferenced_vertices_dropped"], 1113);
  EXPECT_EQ(r["mesh"]["genus"], 0);
}

TEST_F(BakeCli, PolygonsDegenerateAndUnreferencedAreRepairedAndCounted) {
  // A cube of quads, one extra unused vertex, and one degenerate triangle. OFF, because
  // OpenMesh's OBJ reader already drops faces that repeat a corner.
  const std::string mesh =
      "OFF\n9 7 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n9 9 9\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n3 0 0 1\n";
  const auto result = check(write("cube.off", mesh), write("p.json", kOneCube));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const nlohmann::json r = readReport();
  EXPECT_EQ(r["mesh"]["polygons_triangulated"], 6);
  EXPECT_EQ(r["mesh"]["degenerate_faces_dropped"], 1);
  EXPECT_EQ(r["mesh"]["unreferenced_vertices_dropped"], 1);
  EXPECT_EQ(r["mesh"]["triangles"], 12);
}

TEST_F(BakeCli, RepairRemovesAFinAndSaysWhatItChanged) {
  // A closed tetrahedron with a fin: a fifth triangle on its edge 1-2.
  const std::string mesh = "OFF\n5 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n"
                           "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 1 2 4\n";
  const fs::path path = write("fin.off", mesh);
  expectRefused(check(path, write("p.json", kOneCube)),
                {"fin.off", "not edge-manifold", "use --repair", "1 non-manifold edge split"});
  const auto result = check(path, write("p.json", kOneCube), {"--repair"});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("cubist-bake: warning: fin.off: --repair changed the mesh: 1 non-manifold edge split, 1 "
                               "unpaired face on such an edge removed"),
            std::string::npos)
      << result.output;
  const nlohmann::json r = readReport();
  EXPECT_EQ(r["mesh"]["triangles"], 4);
  EXPECT_EQ(r["mesh"]["repair"]["non_manifold_edges"], 1);
  EXPECT_EQ(r["mesh"]["repair"]["unpaired_faces_removed"], 1);
  EXPECT_EQ(r["mesh"]["repair"]["duplicate_faces_removed"], 0);
  EXPECT_EQ(r["cache"]["options"]["repair"], true);
  EXPECT_EQ(r["warnings"].size(), 1u);
}

// --- polycube input ----------------------------------------------------------------------

TEST_F(BakeCli, PolycubeNotJson) {
  expectRefused(bake(write("t.off", kTetrahedron), write("bad.json", "{cells: ")), {"bad.json"});
}

TEST_F(BakeCli, PolycubeWrongVersion) {
  const std::string p = R"({"format":"cubist-polycube","version":7,"cell_size":1,
    "origin":[0,0,0],"cells":[[0,0,0]]})";
  expectRefused(bake(write("t.off", kTetrahedron), write("v7.json", p)), {"v7.json", "7", "1"});
}

TEST_F(BakeCli, PolycubeEdgeContact) {
  const std::string p = R"({"format":"cubist-polycube","version":1,"cell_size":1,
    "origin":[0,0,0],"cells":[[0,0,0],[1,1,0]]})";
  expectRefused(bake(write("t.off", kTetrahedron), write("edge.json", p)),
                {"edge.json", "[0,0,0]", "[1,1,0]"});
}

TEST_F(BakeCli, PolycubeCornerContact) {
  const std::string p = R"({"format":"cubist-polycube","version":1,"cell_size":1,
    "origin":[0,0,0],"cells":[[0,0,0],[1,1,1]]})";
  expectRefused(bake(write("t.off", kTetrahedron), write("corner.json", p)),
                {"corner.json", "[0,0,0]", "[1,1,1]"});
}

TEST_F(BakeCli, GenusMismatchGivesBothNumbers) {
  // A ring of 8 cells around an empty centre: genus 1, against a genus-0 tetrahedron.
  const std::string p = R"({"format":"cubist-polycube","version":1,"cell_size":1,
    "origin":[0,0,0],"cells":[[0,0,0],[1,0,0],[2,0,0],[0,1,0],[2,1,0],[0,2,0],[1,2,0],[2,2,0]]})";
  expectRefused(bake(write("t.off", kTetrahedron), write("ring.json", p)),
                {"genus 1", "genus 0"});
}

// --- strokes input -----------------------------------------------------------------------

TEST_F(BakeCli, StrokePointFarFromTheSurface) {
  const std::string s = R"({"format":"cubist-strokes","version":1,"strokes":[
    {"name":"far","closed":false,"mesh":[[0.1,0.1,0.0],[50,50,50]],
     "polycube":[[0.1,0.1,0.0],[0.5,0.5,0.0]]}]})";
  expectRefused(bake(write("t.off", kTetrahedron), write("p.json", kOneCube),
                     {"--strokes", write("far.json", s).string()}),
                {"far.json", "far", "point 1", "--snap-tolerance"});
}

TEST_F(BakeCli, StrokeWithoutItsPolycubeSide) {
  const std::string s = R"({"format":"cubist-strokes","version":1,"strokes":[
    {"name":"lonely","closed":false,"mesh":[[0.1,0.1,0.0],[0.5,0.1,0.0]],"polycube":[]}]})";
  expectRefused(bake(write("t.off", kTetrahedron), write("p.json", kOneCube),
                     {"--strokes", write("lonely.json", s).string()}),
                {"lonely.json", "lonely", "polycube"});
}

TEST_F(BakeCli, StrokesWrongFormat) {
  expectRefused(bake(write("t.off", kTetrahedron), write("p.json", kOneCube),
                     {"--strokes", write("s.json", R"({"format":"other","version":1})").string()}),
                {"s.json", "cubist-strokes"});
}

TEST_F(BakeCli, UnwritableOutputLeavesNothing) {
  const auto result = runProcess({CUBIST_BAKE_EXE, "--mesh", kBunnyMesh.string(), "--polycube",
                                  kBunnyPolycube.string(), "-o",
                                  (dir_ / "no-such-dir" / "a.cubist").string()});
  EXPECT_EQ(result.exitCode, 1) << result.output;
  EXPECT_NE(result.output.find("no-such-dir"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("-o"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(dir_ / "no-such-dir"));
}

TEST_F(BakeCli, BakesWithoutStrokesFromDefaultCorrespondences) {
  const auto result = bake(kBunnyMesh, kBunnyPolycube, {"--levels", "3"});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const nlohmann::json r = readReport();
  EXPECT_NE(r["polycube_map"]["correspondences"].get<std::string>().find("default"), std::string::npos);
  EXPECT_GT(r["polycube_map"]["patches"].get<int>(), 20);
}

}  // namespace

namespace {

// The left-ear loop runs one way round on the mesh and the other way on the polycube, so the
// ear lies to its left on M but to its right on P: the two segmentations cannot match.
TEST_F(BakeCli, InconsistentStrokesNameTheStrokesAndWriteDebugFiles) {
  std::ifstream in(kBunnyStrokes);
  nlohmann::json strokes = nlohmann::json::parse(in);
  for (auto& stroke : strokes["strokes"])
    if (stroke["name"] == "left-ear") {
      auto points = stroke["polycube"].get<std::vector<std::vector<double>>>();
      std::reverse(points.begin(), points.end());
      stroke["polycube"] = points;
    }
  const fs::path file = write("reversed.json", strokes.dump());
  const auto result = bake(kBunnyMesh, kBunnyPolycube,
                           {"--strokes", file.string(), "--debug-dir", (dir_ / "debug").string()});
  expectRefused(result, {"reversed.json", "left-ear", "segmentation-mesh.ply"});
  EXPECT_GT(fs::file_size(dir_ / "debug" / "segmentation-mesh.ply"), 0u);
  EXPECT_GT(fs::file_size(dir_ / "debug" / "segmentation-polycube.ply"), 0u);
}

}  // namespace

namespace {

// bunny-small stretched by 1.25 along x about its middle: a real mesh file (and its strokes,
// with the same deformation applied to their mesh points) that the polycube still fits.
// (Stretching along y or z, or bending, moves the snapped strokes' paths so much that the
// body loops no longer cut the surfaces alike.)
std::array<double, 3> deform(std::array<double, 3> p) {
  const double middle = -0.017;
  return {middle + 1.25 * (p[0] - middle), p[1], p[2]};
}

class MorphBake : public BakeCli {
protected:
  // Writes bunny-wide.off and bunny-wide.strokes.json into the test folder.
  void writeWideBunny() {
    std::ifstream in(kBunnyMesh);
    std::string header;
    std::size_t vertices = 0, faces = 0, edges = 0;
    in >> header >> vertices >> faces >> edges;
    std::ostringstream off;
    off.precision(9);
    off << "OFF\n" << vertices << ' ' << faces << " 0\n";
    std::vector<std::array<double, 3>> wide;
    for (std::size_t v = 0; v < vertices; ++v) {
      std::array<double, 3> p{};
      in >> p[0] >> p[1] >> p[2];
      const std::array<double, 3> q = wide.emplace_back(deform(p));
      off << q[0] << ' ' << q[1] << ' ' << q[2] << '\n';
    }
    std::string line, faceLines;
    std::getline(in, line);
    while (std::getline(in, line)) faceLines += line + '\n';
    off << faceLines;
    wideMesh_ = write("bunny-wide.off", off.str());
    writePaintedCopy(wide, faces, faceLines);

    std::ifstream strokesIn(kBunnyStrokes);
    nlohmann::json strokes = nlohmann::json::parse(strokesIn);
    for (auto& stroke : strokes["strokes"]) {
      auto points = stroke["mesh"].get<std::vector<std::array<double, 3>>>();
      for (auto& p : points) p = deform(p);
      stroke["mesh"] = points;
    }
    wideStrokes_ = write("bunny-wide.strokes.json", strokes.dump());
  }

  // The per-texel weights the painted tests use: linear in x across the wide bunny, 0 to 1.
  static double paintedWeight(double x) { return std::clamp((x - kPaintedFrom) / (kPaintedTo - kPaintedFrom), 0.0, 1.0); }
  static constexpr double kPaintedFrom = -0.115, kPaintedTo = 0.08;  // about the wide bunny's x extent

  // bunny-wide-painted.ply: the wide bunny with paintedWeight as grey vertex colours (uchar),
  // as a paint program exports a painted copy of the target mesh.
  void writePaintedCopy(const std::vector<std::array<double, 3>>& positions, std::size_t faces,
                        const std::string& offFaceLines) {
    std::ostringstream ply;
    ply.precision(9);
    ply << "ply\nformat ascii 1.0\nelement vertex " << positions.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
           "property uchar blue\nelement face "
        << faces << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& p : positions) {
      const int grey = int(std::lround(255.0 * paintedWeight(p[0])));
      ply << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << grey << ' ' << grey << ' ' << grey << '\n';
    }
    ply << offFaceLines;  // "3 a b c" lines: the same in PLY's ASCII face list
    paintedMesh_ = write("bunny-wide-painted.ply", ply.str());
  }

  cubist::test::ProcessResult bakeMorph(std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"--strokes", kBunnyStrokes.string(), "--mesh", wideMesh_.string(),
                                     "--strokes", wideStrokes_.string(), "--levels", "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    return bake(kBunnyMesh, kBunnyPolycube, args);
  }

  // The morph sample at the default levels into `out` (outside the test folder, for the
  // runtime's tests), with `extra` arguments.
  cubist::test::ProcessResult bakeMorphSample(const fs::path& out, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {CUBIST_BAKE_EXE, "--mesh", kBunnyMesh.string(), "--polycube",
                                     kBunnyPolycube.string(), "--strokes", kBunnyStrokes.string(),
                                     "--mesh", wideMesh_.string(), "--strokes", wideStrokes_.string(),
                                     "-o", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return runProcess(args);
  }

  fs::path wideMesh_, wideStrokes_, paintedMesh_;
};

TEST_F(MorphBake, TwoMeshesGiveOneNamedTarget) {
  writeWideBunny();
  const auto result = bakeMorph();
  ASSERT_EQ(result.exitCode, 0) << result.output;
  std::ifstream in(report());
  const nlohmann::json r = nlohmann::json::parse(in);
  ASSERT_EQ(r["morph_targets"].size(), 1u);
  const nlohmann::json& target = r["morph_targets"][0];
  EXPECT_EQ(target["name"], "bunny-wide");
  EXPECT_EQ(target["mesh"]["triangles"], r["mesh"]["triangles"]);
  // Its own map onto the stretched mesh (relative Hausdorff 0.044 at --levels 3 when written).
  EXPECT_LT(target["polycube_map"]["hausdorff"].get<double>(), 0.06);
  // The stretch moves the ends by 0.25 * 0.078 ~ 0.02: the target's offsets hold that on
  // top of the base displacement.
  EXPECT_GT(target["largest_offset"].get<double>(), 0.015);
  EXPECT_LT(target["largest_offset"].get<double>(), 0.05);
  std::ifstream file(asset(), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_NE(bytes.find("MTGT"), std::string::npos);
  EXPECT_NE(bytes.find("bunny-wide"), std::string::npos);
}

// The morph sample asset the runtime's morph tests draw (ctest fixture CubistMorphAsset):
// bunny-small with bunny-wide as its one target, at the default levels as sample.cubist.
TEST_F(MorphBake, WritesTheMorphSampleAsset) {
  writeWideBunny();
  const fs::path out = fs::path(CUBIST_TEST_OUTPUT_DIR) / "morph.cubist";
  const auto result = bakeMorphSample(out);
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_GT(fs::file_size(out), 0u);
}

// The painted sample (ctest fixture CubistSampleAsset): morph.cubist's target with the
// linear paintedWeight over it, for the runtime's per-texel weight tests and golden.
TEST_F(MorphBake, WritesThePaintedMorphSampleAsset) {
  writeWideBunny();
  const fs::path out = fs::path(CUBIST_TEST_OUTPUT_DIR) / "morph-painted.cubist";
  const auto result = bakeMorphSample(out, {"--morph-weights", "bunny-wide=" + paintedMesh_.string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_TRUE(cubist::readAsset(out).morphTargets.at(0).weights.has_value());
}

// The painted weights reach the asset through the target's own map: at every texel where the
// target moves, the blend at weight 1 moves the surface by the painted weight at the target's
// point, the linear paintedWeight there (to the colours' 8 bits and the weights' grid of 1/128).
TEST_F(MorphBake, PaintedWeightsFollowTheTargetsMap) {
  writeWideBunny();
  const auto result = bakeMorph({"--morph-weights", "bunny-wide=" + paintedMesh_.string()});
  ASSERT_EQ(result.exitCode, 0) << result.output;
  std::ifstream in(report());
  const nlohmann::json target = nlohmann::json::parse(in)["morph_targets"][0];
  EXPECT_LT(target["weights"]["farthest_texel"].get<double>(), 1e-3);
  EXPECT_GT(target["weights"]["mean"].get<double>(), 0.2);
  EXPECT_LT(target["weights"]["mean"].get<double>(), 0.8);

  const cubist::Asset painted = cubist::readAsset(asset());
  cubist::Asset plain = painted;
  plain.morphTargets[0].weights.reset();
  cubist::QuadMesh base;
  for (const glm::vec3& p : painted.base.positions) base.positions.emplace_back(p);
  base.quads = painted.base.quads;
  const cubist::AccPatches patches = cubist::buildAccPatches(base);
  cubist::MorphBlend full;
  full.count = 1;
  full.weights = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  uint32_t r = 0;  // every face at the finest tile size: texels where they are, interpolated between
  for (uint32_t f = 0; f < painted.base.quads.size(); ++f) r = std::max(r, painted.displacement->tile(f).size);
  std::size_t checked = 0;
  double worst = 0.0;
  for (uint32_t f = 0; f < painted.base.quads.size(); ++f)
    for (uint32_t j = 0; j <= r; ++j)
      for (uint32_t i = 0; i <= r; ++i) {
        const float u = float(i) / float(r), v = float(j) / float(r);
        const glm::dvec3 rest(cubist::displacedPosition(plain, patches, f, u, v, float(r)));
        const glm::dvec3 moved(cubist::displacedPosition(plain, patches, f, u, v, float(r), full));
        const glm::dvec3 blended(cubist::displacedPosition(painted, patches, f, u, v, float(r), full));
        const glm::dvec3 step = moved - rest;
        if (glm::length(step) < 0.004) continue;  // too short a move to read its weight from
        const double weight = glm::dot(blended - rest, step) / glm::dot(step, step);
        worst = std::max(worst, std::abs(weight - paintedWeight(moved.x)));
        ++checked;
      }
  EXPECT_GT(checked, 1000u);
  EXPECT_LT(worst, 0.01) << checked << " texels";
  std::cout << checked << " texels checked, largest weight error " << worst << "\n";
}

TEST_F(MorphBake, BadPaintedWeightsAreRefused) {
  writeWideBunny();
  expectRefused(bakeMorph({"--morph-weights", "bunny-tall=" + paintedMesh_.string()}),
                {"no morph target 'bunny-tall'"});
  expectRefused(bakeMorph({"--morph-weights", "bunny-wide"}), {"NAME=FILE"});
  expectRefused(bakeMorph({"--morph-weights", "bunny-wide=" + paintedMesh_.string(), "--morph-weights",
                           "bunny-wide=" + paintedMesh_.string()}),
                {"has weights already"});
  expectRefused(bakeMorph({"--morph-weights", "bunny-wide=" + wideMesh_.string()}),
                {"bunny-wide.off", "has no colour", "vertex colours"});
  // The rest mesh painted instead of the target: its surface is not the wide bunny's.
  std::ifstream plyIn(paintedMesh_);
  std::string ply((std::istreambuf_iterator<char>(plyIn)), std::istreambuf_iterator<char>());
  const fs::path shifted = write("shifted.ply", [&] {
    std::istringstream lines(ply);
    std::ostringstream out;
    out.precision(9);
    std::string line;
    bool body = false;
    while (std::getline(lines, line)) {
      std::istringstream fields(line);
      double x = 0, y = 0, z = 0;
      int rgb[3];
      if (body && (fields >> x >> y >> z >> rgb[0] >> rgb[1] >> rgb[2]) && fields.eof())
        out << x << ' ' << y + 0.02 << ' ' << z << ' ' << rgb[0] << ' ' << rgb[1] << ' ' << rgb[2] << '\n';
      else
        out << line << '\n';
      if (line == "end_header") body = true;
    }
    return out.str();
  }());
  expectRefused(bakeMorph({"--morph-weights", "bunny-wide=" + shifted.string()}),
                {"shifted.ply", "away from", "paint a copy"});
}

TEST_F(MorphBake, StrokesForSomeMeshesOnlyAreRefused) {
  writeWideBunny();
  expectRefused(bake(kBunnyMesh, kBunnyPolycube,
                     {"--strokes", kBunnyStrokes.string(), "--mesh", wideMesh_.string()}),
                {"2 --mesh but 1 --strokes"});
}

TEST_F(MorphBake, TargetsNeedVectorDisplacementAndDistinctNames) {
  writeWideBunny();
  expectRefused(bakeMorph({"--displacement", "normal"}), {"vector displacement"});
  expectRefused(bake(kBunnyMesh, kBunnyPolycube,
                     {"--mesh", wideMesh_.string(), "--mesh", wideMesh_.string()}),
                {"bunny-wide", "used by", "rename"});
}

}  // namespace
