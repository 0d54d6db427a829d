// Whole cubist-edit sessions replayed under Xvfb on lavapipe: the bunny-small strokes drawn as
// mouse paths (placed with the editor's own cameras), the live segmentation's grey-then-valid
// sequence against goldens, Save, and the Bake action against a bake of the content file; undo
// and redo; and a saved sketch reopened and saved again.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cubist/editor/live_segmentation.h"
#include "cubist/editor/replay.h"
#include "cubist/editor/view_layout.h"
#include "image_compare.h"
#include "runtime_test_support.h"

namespace cubist::test {
namespace {

namespace fs = std::filesystem;
using editor::ViewPreset;

const fs::path kContent = CUBIST_CONTENT_DIR;
const fs::path kMesh = kContent / "meshes" / "bunny-small.off";
const fs::path kPolycube = kContent / "bunny-small.polycube.json";
const fs::path kStrokes = kContent / "bunny-small.strokes.json";
// Small enough for CI; the live segmentation does not depend on it, the bake does.
constexpr int kLevels = 3;
constexpr int kWidth = 960, kHeight = 540;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / "editor" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

BakeSettings settings() {
  BakeSettings s;
  s.meshPath = kMesh;
  s.polycubePath = kPolycube;
  s.levels = kLevels;
  return s;
}

bool canReplay() {
  const std::string xvfb = CUBIST_XVFB_RUN;
  return !xvfb.empty() && xvfb.find("NOTFOUND") == std::string::npos && xvfbRunAvailable();
}

ProcessResult runEditor(const std::vector<std::string>& args) {
  std::vector<std::string> command = {CUBIST_XVFB_RUN, "-a", "-s", "-screen 0 1280x800x24", CUBIST_EDIT_EXE, "--validate"};
  command.insert(command.end(), args.begin(), args.end());
  ProcessResult run = runProgram(command);
  std::cout << run.out;
  return run;
}

// Builds a replay the way a person would use the editor: keys, pointer moves, drags.
class Session {
public:
  Session(const editor::EditorInputs& inputs)
      : queries_{SurfaceQuery(inputs.mesh.loaded.mesh), SurfaceQuery(inputs.polycubeTriangles)},
        framings_{editor::framingOf(inputs.mesh.loaded.mesh), editor::framingOf(inputs.polycubeTriangles)},
        panes_(editor::paneRects(kWidth, kHeight)) {
    replay_.width = kWidth;
    replay_.height = kHeight;
  }

  void frame(double x, double y, bool left, std::vector<std::string> keys = {}, bool ctrl = false, bool shift = false) {
    editor::ReplayFrame f;
    f.input.shift = shift;
    f.input.mouseX = x;
    f.input.mouseY = y;
    f.input.buttons = {left, false, false};
    f.input.keysPressed = std::move(keys);
    f.input.ctrl = ctrl;
    replay_.frames.push_back(f);
  }
  void keys(std::vector<std::string> names, bool ctrl = false) {
    frame(panes_[0].x + 10.0, panes_[0].y + 10.0, false, std::move(names), ctrl);
  }
  void waitAndShoot(editor::ReplayWait wait, const std::optional<std::string>& screenshot) {
    editor::ReplayFrame f;
    f.input.mouseX = panes_[0].x + 10.0;
    f.input.mouseY = panes_[0].y + 10.0;
    f.wait = wait;
    f.screenshot = screenshot;
    replay_.frames.push_back(f);
  }

  // How many of `points`, from `first` on, show in the preset's view (linked cameras: both panes
  // take it), each the first surface point under its pixel and at least 5 pixels from the one
  // before (the editor adds a point every 4): what one drag can draw there.
  std::size_t visibleRun(std::size_t side, ViewPreset preset, const std::vector<glm::dvec3>& points,
                         std::size_t first) const {
    const runtime::PaneCamera camera = editor::presetCamera(preset, framings_[side], panes_[side].aspect());
    std::optional<glm::dvec3> before;
    std::size_t n = 0;
    for (std::size_t i = first; i < points.size(); ++i, ++n) {
      const std::optional<glm::dvec3> w = editor::projectToWindow(points[i], camera, panes_[side], framings_[side]);
      const std::optional<RayHit> hit =
          w ? editor::pickSurface(queries_[side], w->x, w->y, camera, panes_[side], framings_[side]) : std::nullopt;
      if (!hit || glm::length(hit->point - points[i]) > 1e-3 * double(framings_[side].radius) ||
          (before && std::hypot(w->x - before->x, w->y - before->y) < 5.0))
        break;
      before = w;
    }
    return n;
  }

  // Draws the points as a person would: in the view preset that shows most of them from the
  // start, one drag through their pixels (a frame each); where a view shows only part (a loop
  // around an ear), the camera turns to the next preset and a Shift-drag continues the stroke.
  // Returns the number of drags (each one undo step).
  int drawStroke(std::size_t side, const std::vector<glm::dvec3>& points, bool closeNext) {
    int drags = 0;
    const ViewPreset presets[] = {ViewPreset::ThreeQuarter, ViewPreset::Front, ViewPreset::Right, ViewPreset::Left,
                                  ViewPreset::Back, ViewPreset::Top, ViewPreset::Bottom, ViewPreset::BackRight,
                                  ViewPreset::BackLeft, ViewPreset::FrontLeft};
    for (std::size_t first = 0; first < points.size();) {
      ViewPreset best = presets[0];
      std::size_t run = 0;
      for (ViewPreset preset : presets)
        if (const std::size_t n = visibleRun(side, preset, points, first); n > run) {
          run = n;
          best = preset;
        }
      EXPECT_GE(run, 1u) << "no view preset shows point " << first << " of a stroke on side " << side;
      if (run == 0) return drags;
      ++drags;
      const double cx = panes_[side].x + panes_[side].width / 2.0, cy = panes_[side].y + 5.0;
      std::vector<std::string> pressed = {std::string(1, "0123456789"[int(best)])};
      if (closeNext && first == 0) pressed.push_back("O");
      frame(cx, cy, false, pressed);
      const runtime::PaneCamera camera = editor::presetCamera(best, framings_[side], panes_[side].aspect());
      std::vector<glm::dvec3> pixels;
      for (std::size_t i = first; i < first + run; ++i)
        pixels.push_back(*editor::projectToWindow(points[i], camera, panes_[side], framings_[side]));
      const bool append = first > 0;
      frame(pixels[0].x, pixels[0].y, false, {}, false, append);
      for (const glm::dvec3& w : pixels) frame(w.x, w.y, true, {}, false, append);
      frame(pixels.back().x, pixels.back().y, false);
      first += run;
    }
    return drags;
  }

  fs::path write(const fs::path& path) const {
    std::ofstream(path) << replay_.json();
    return path;
  }

private:
  std::array<SurfaceQuery, 2> queries_;
  std::array<editor::Framing, 2> framings_;
  std::array<editor::PaneRect, 2> panes_;
  editor::Replay replay_;
};

void expectGolden(const fs::path& actual, const std::string& name) {
  ASSERT_TRUE(fs::exists(actual)) << actual;
  const fs::path golden = fs::path(CUBIST_SOURCE_DIR) / "tests/golden" / (name + ".png");
  const char* update = std::getenv("CUBIST_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    fs::copy_file(actual, golden, fs::copy_options::overwrite_existing);
    std::cout << "updated " << golden.string() << '\n';
    return;
  }
  // The interface's text and the strokes' lines are drawn by the same rasteriser each run;
  // the tolerance covers lavapipe's rounding of the shaded surfaces.
  ImageTolerance tolerance;
  tolerance.pixelThreshold = 8.0f / 255.0f;
  tolerance.maxFailingFraction = 0.003;
  const ImageComparison comparison = compareToGolden(actual, golden, tolerance, actual.parent_path(), name);
  EXPECT_TRUE(comparison.passed) << comparison.summary;
}

nlohmann::json readJson(const fs::path& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}

// The bunny-small strokes drawn stroke by stroke, each on M then on P, with a screenshot of the
// segmentation after each pair; saved; baked from the editor; the asset shown.
TEST(EditorReplay, DrawsTheBunnyStrokesAndBakesWhatTheContentFileBakes) {
  if (!canReplay()) GTEST_SKIP() << "xvfb-run is not installed: no display for the editor's window";
  const fs::path dir = freshDir("bunny");
  const editor::EditorInputs inputs = editor::loadEditorInputs(settings(), std::nullopt);
  const StrokeFile content = readStrokes(kStrokes);
  Session session(inputs);
  session.waitAndShoot(editor::ReplayWait::Segmentation, "segmentation-0.png");
  for (std::size_t s = 0; s < content.strokes.size(); ++s) {
    session.drawStroke(0, content.strokes[s].meshPoints, content.strokes[s].closed);
    if (s == 3) {
      // The last stroke first given the wrong counterpart (the one before's): it runs along that
      // stroke on P, the baker refuses it, everything greys and its message shows beside the
      // stroke; undone, and drawn again right.
      const int drags = session.drawStroke(1, content.strokes[2].polycubePoints, false);
      session.waitAndShoot(editor::ReplayWait::Segmentation, "segmentation-wrong.png");
      for (int d = 0; d < drags; ++d) session.keys({"Z"}, /*ctrl=*/true);
    }
    session.drawStroke(1, content.strokes[s].polycubePoints, false);
    session.waitAndShoot(editor::ReplayWait::Segmentation, "segmentation-" + std::to_string(s + 1) + ".png");
  }
  session.keys({"S"}, /*ctrl=*/true);
  session.keys({"B"});
  session.waitAndShoot(editor::ReplayWait::Bake, std::nullopt);
  session.keys({"A"});
  session.waitAndShoot(editor::ReplayWait::Idle, "baked-asset.png");
  const fs::path saved = dir / "drawn.strokes.json";
  const ProcessResult run = runEditor({"--mesh", kMesh.string(), "--polycube", kPolycube.string(), "--levels",
                                       std::to_string(kLevels), "--save", saved.string(), "-o", dir.string(),
                                       "--replay", session.write(dir / "bunny.replay.json").string()});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");  // validation on: silent

  // The strokes as drawn: the same points (picked back from their own pixels), closed alike.
  const StrokeFile drawn = readStrokes(saved);
  ASSERT_EQ(drawn.strokes.size(), content.strokes.size());
  const double diagonal = 2.0 * double(editor::framingOf(inputs.mesh.loaded.mesh).radius);
  for (std::size_t s = 0; s < drawn.strokes.size(); ++s) {
    EXPECT_EQ(drawn.strokes[s].closed, content.strokes[s].closed) << s;
    ASSERT_EQ(drawn.strokes[s].meshPoints.size(), content.strokes[s].meshPoints.size()) << s;
    ASSERT_EQ(drawn.strokes[s].polycubePoints.size(), content.strokes[s].polycubePoints.size()) << s;
    for (std::size_t i = 0; i < drawn.strokes[s].meshPoints.size(); ++i)
      EXPECT_LT(glm::length(drawn.strokes[s].meshPoints[i] - content.strokes[s].meshPoints[i]), 1e-3 * diagonal);
  }
  for (int k = 0; k <= 4; ++k)
    expectGolden(dir / ("segmentation-" + std::to_string(k) + ".png"), "editor-segmentation-" + std::to_string(k));
  expectGolden(dir / "segmentation-wrong.png", "editor-segmentation-wrong");
  expectGolden(dir / "baked-asset.png", "editor-baked-asset");

  // The editor's bake against the content file's, by the baker in-process with the same settings.
  BakeSettings reference = settings();
  reference.strokesPath = kStrokes;
  reference.mode = BakeMode::Asset;
  reference.outputPath = dir / "reference.cubist";
  WarningSink warnings;
  const BakeResult expected = bake(reference, warnings);
  ASSERT_TRUE(expected.map);
  const nlohmann::json report = readJson(dir / "edited.report.json");
  const nlohmann::json& map = report["polycube_map"];
  const MapMetrics& m = expected.map->metrics;
  std::cout << "editor bake: angle " << map["angle_distortion"] << ", area " << map["area_distortion"] << ", Hausdorff "
            << map["hausdorff"] << ", flipped " << map["flipped_elements"] << "; content file: " << m.angleDistortion
            << ", " << m.areaDistortion << ", " << m.hausdorff << ", " << m.flippedElements << "\n";
  // The drawn points are where the pointer's rays meet M, the file's lie up to 5e-5 off it (its
  // five decimals), so the strokes snap a little apart. Measured at --levels 3: 28 patches
  // against 27, angle and area within 0.7%, Hausdorff within 8%; the tolerances below leave room
  // for that, and a stroke drawn in the wrong place or order breaks them all by far.
  const auto patches = double(map["patches"].get<std::size_t>());
  EXPECT_NEAR(patches, double(expected.map->segmentation.meshPatches.size()), 0.1 * patches);
  EXPECT_NEAR(map["angle_distortion"].get<double>(), m.angleDistortion, 0.02 * m.angleDistortion);
  EXPECT_NEAR(map["area_distortion"].get<double>(), m.areaDistortion, 0.02 * m.areaDistortion);
  EXPECT_NEAR(map["hausdorff"].get<double>(), m.hausdorff, 0.2 * m.hausdorff);
  EXPECT_EQ(map["flipped_elements"].get<std::size_t>(), m.flippedElements);
  EXPECT_EQ(report["base_mesh"]["faces"], expected.asset->base.quads.size());
}

// A stroke drawn, undone (Ctrl+Z: nothing to save), redone (Ctrl+Y), deleted (Delete), undone
// again; then the saved file reopened and saved unchanged.
TEST(EditorReplay, UndoRedoSaveAndReload) {
  if (!canReplay()) GTEST_SKIP() << "xvfb-run is not installed: no display for the editor's window";
  const fs::path dir = freshDir("undo");
  const editor::EditorInputs inputs = editor::loadEditorInputs(settings(), std::nullopt);
  const StrokeFile content = readStrokes(kStrokes);
  const StrokeSpec& back = content.strokes[2];
  Session session(inputs);
  session.drawStroke(0, back.meshPoints, back.closed);
  session.drawStroke(1, back.polycubePoints, false);
  session.keys({"S"}, true);  // saves 1 stroke
  session.waitAndShoot(editor::ReplayWait::Idle, std::nullopt);
  const fs::path afterDraw = dir / "after-draw.strokes.json";
  const std::vector<std::string> common = {"--mesh", kMesh.string(), "--polycube", kPolycube.string(), "--levels",
                                           std::to_string(kLevels), "-o", dir.string()};
  auto args = [&](std::vector<std::string> extra) {
    std::vector<std::string> all = common;
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  ASSERT_EQ(runEditor(args({"--save", afterDraw.string(), "--replay", session.write(dir / "draw.json").string()})).exitCode, 0);
  ASSERT_EQ(readStrokes(afterDraw).strokes.size(), 1u);

  // Reopened: undo has nothing to undo (the opened sketch is where history starts); Delete on
  // the stroke, then Ctrl+Z brings it back, Ctrl+Y removes it again, Ctrl+Z once more.
  Session edits(inputs);
  edits.keys({"Tab"});
  edits.keys({"Delete"});
  edits.keys({"S"}, true);
  edits.keys({"Z"}, true);
  edits.keys({"S"}, true);
  edits.keys({"Y"}, true);
  edits.keys({"S"}, true);
  edits.keys({"Z"}, true);
  edits.keys({"S"}, true);
  const fs::path reopened = dir / "reopened.strokes.json";
  const ProcessResult run =
      runEditor(args({"--strokes", afterDraw.string(), "--save", reopened.string(), "--replay",
                      edits.write(dir / "edits.json").string()}));
  ASSERT_EQ(run.exitCode, 0) << run.err;
  // The prints say what each save held: 0, 1, 0, 1 strokes.
  std::vector<std::string> saves;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("cubist-edit: saved ", 0) == 0) saves.push_back(line.substr(19, line.find(' ', 19) - 19));
  EXPECT_EQ(saves, (std::vector<std::string>{"0", "1", "0", "1"}));
  // The last save holds the reopened stroke as it was read.
  std::ifstream a(afterDraw), b(reopened);
  const std::string first((std::istreambuf_iterator<char>(a)), {}), second((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(first, second);
}

}  // namespace
}  // namespace cubist::test
