// Whole cubist-edit sessions replayed under Xvfb on lavapipe: the bunny-small strokes drawn as
// mouse paths (placed with the editor's own cameras), the live segmentation's grey-then-valid
// sequence against goldens, Save, and the Bake action against a bake of the content file; undo
// and redo; a saved sketch reopened and saved again; and the Paint mode: a stroke painted over P
// on a baked asset, checked texel by texel, against a golden, and its atlas through oiiotool.
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cubist/editor/live_segmentation.h"
#include "cubist/editor/paint_mode.h"
#include "cubist/engine/paint_sampling.h"
#include "cubist/paint/paint_export.h"
#include "cubist/paint/polycube_link.h"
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
                         std::size_t first, double tolerance = 1e-3) const {
    const runtime::PaneCamera camera = editor::presetCamera(preset, framings_[side], panes_[side].aspect());
    std::optional<glm::dvec3> before;
    std::size_t n = 0;
    for (std::size_t i = first; i < points.size(); ++i, ++n) {
      const std::optional<glm::dvec3> w = editor::projectToWindow(points[i], camera, panes_[side], framings_[side]);
      const std::optional<RayHit> hit =
          w ? editor::pickSurface(queries_[side], w->x, w->y, camera, panes_[side], framings_[side]) : std::nullopt;
      if (!hit || glm::length(hit->point - points[i]) > tolerance * double(framings_[side].radius) ||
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

  // The point's pixel in the preset that shows it (pressing that preset's key first); the point
  // may lie a little off the surface (2% of the radius).
  std::optional<glm::dvec3> showPoint(std::size_t side, const glm::dvec3& point) {
    for (int p = 0; p <= 9; ++p) {
      const auto preset = ViewPreset(p);
      if (visibleRun(side, preset, {point}, 0, 0.02) == 0) continue;
      frame(panes_[side].x + panes_[side].width / 2.0, panes_[side].y + 5.0, false, {std::string(1, char('0' + p))});
      const runtime::PaneCamera camera = editor::presetCamera(preset, framings_[side], panes_[side].aspect());
      return editor::projectToWindow(point, camera, panes_[side], framings_[side]);
    }
    return std::nullopt;
  }
  void click(const glm::dvec3& pixel) {
    frame(pixel.x, pixel.y, false);
    frame(pixel.x, pixel.y, true);
    frame(pixel.x, pixel.y, false);
  }
  void dragBy(const glm::dvec3& pixel, double dx, double dy, int steps) {
    frame(pixel.x, pixel.y, false);
    for (int i = 0; i <= steps; ++i) frame(pixel.x + dx * i / steps, pixel.y + dy * i / steps, true);
    frame(pixel.x + dx, pixel.y + dy, false);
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
      // The last stroke first drawn backwards on P: the regions it bounds no longer match and
      // go grey, the others keep their colours (the paper's Fig. 5); undone.
      std::vector<glm::dvec3> reversed(content.strokes[s].polycubePoints.rbegin(), content.strokes[s].polycubePoints.rend());
      const int drags = session.drawStroke(1, reversed, false);
      session.waitAndShoot(editor::ReplayWait::Segmentation, "segmentation-partial.png");
      for (int d = 0; d < drags; ++d) session.keys({"Z"}, /*ctrl=*/true);
    }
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
  session.keys({"N"});  // Paint mode on the asset just baked (P's points from --polycube)
  const fs::path saved = dir / "drawn.strokes.json";
  const ProcessResult run = runEditor({"--mesh", kMesh.string(), "--polycube", kPolycube.string(), "--levels",
                                       std::to_string(kLevels), "--save", saved.string(), "-o", dir.string(),
                                       "--replay", session.write(dir / "bunny.replay.json").string()});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");  // validation on: silent
  EXPECT_NE(run.out.find("cubist-edit: painting " + (dir / "edited.cubist").string() + ": "), std::string::npos) << run.out;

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
  expectGolden(dir / "segmentation-partial.png", "editor-segmentation-partial");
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
  // Move mode: M's side of the stroke dragged 20 pixels by its second point, towards the pane's
  // middle (so the pointer stays on the bunny), then saved.
  session.keys({"M"});
  const std::optional<glm::dvec3> grab = session.showPoint(0, back.meshPoints[1]);
  ASSERT_TRUE(grab);
  const editor::PaneRect pane = editor::paneRects(kWidth, kHeight)[0];
  const glm::dvec2 towards = glm::normalize(glm::dvec2(pane.x + pane.width / 2.0, pane.y + pane.height / 2.0) -
                                            glm::dvec2(grab->x, grab->y));
  session.dragBy(*grab, 20.0 * towards.x, 20.0 * towards.y, 5);
  session.keys({"S"}, true);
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
  const StrokeFile moved = readStrokes(afterDraw);
  ASSERT_EQ(moved.strokes.size(), 1u);
  ASSERT_EQ(moved.strokes[0].meshPoints.size(), back.meshPoints.size());
  const SurfaceQuery mesh(inputs.mesh.loaded.mesh);
  const double radius = double(editor::framingOf(inputs.mesh.loaded.mesh).radius);
  for (std::size_t i = 0; i < back.meshPoints.size(); ++i) {
    const double shift = glm::length(moved.strokes[0].meshPoints[i] - back.meshPoints[i]);
    // 20 pixels, seen from the side the preset looks from, moved the points by about 0.2 of
    // the radius along the surface's curve.
    EXPECT_GT(shift, 0.05 * radius) << i;
    EXPECT_LT(shift, 0.4 * radius) << i;
    EXPECT_LT(mesh.closestPoint(moved.strokes[0].meshPoints[i])->distance, 1e-9 * radius) << i;  // back on M
  }
  for (std::size_t i = 0; i < back.polycubePoints.size(); ++i)  // P's side stays
    EXPECT_LT(glm::length(moved.strokes[0].polycubePoints[i] - back.polycubePoints[i]), 1e-3 * radius);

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

// A bad replay stops the editor before it opens a window or writes anything: exit 1 and the
// parser's message (no display needed).
TEST(EditorCli, ABadReplayFailsWithItsMessageAndWritesNothing) {
  const fs::path dir = freshDir("bad");
  const fs::path replay = dir / "bad.replay.json";
  std::ofstream(replay) << R"({"format": "cubist-editor-replay", "version": 1, "frames": [{"mouse": [1]}]})";
  const fs::path out = dir / "out";
  const ProcessResult run = runProgram({CUBIST_EDIT_EXE, "--mesh", kMesh.string(), "--polycube", kPolycube.string(),
                                        "--replay", replay.string(), "-o", out.string()});
  EXPECT_EQ(run.exitCode, 1);
  EXPECT_EQ(run.err, "cubist-edit: error: " + replay.string() +
                         ": frame 0 field 'mouse' must be [x, y] in window pixels, got [1]\n");
  EXPECT_FALSE(fs::exists(out));
}

// Genus 3: the two control points placed by clicks in Points mode on M and on P (the content
// file's, which has no strokes), saved; the tunnel loops follow (the panel counts them).
TEST(EditorReplay, PlacesTheControlPointsOfAGenus3Mesh) {
  if (!canReplay()) GTEST_SKIP() << "xvfb-run is not installed: no display for the editor's window";
  const fs::path dir = freshDir("holes");
  BakeSettings holes;
  holes.meshPath = kContent / "meshes" / "3holes.off";
  holes.polycubePath = kContent / "3holes.polycube.json";
  holes.levels = kLevels;
  const editor::EditorInputs inputs = editor::loadEditorInputs(holes, std::nullopt);
  const StrokeFile content = readStrokes(kContent / "3holes.strokes.json");
  ASSERT_EQ(content.controlPoints.size(), 2u);
  Session session(inputs);
  session.keys({"P"});
  for (const StrokeControlPoint& point : content.controlPoints)
    for (std::size_t side = 0; side < 2; ++side) {  // on P the slot then moves to the other point
      const std::optional<glm::dvec3> pixel = session.showPoint(side, side == 0 ? point.mesh : point.polycube);
      ASSERT_TRUE(pixel) << "no preset shows a control point";
      session.click(*pixel);
    }
  session.waitAndShoot(editor::ReplayWait::Segmentation, "control-points.png");
  session.keys({"S"}, true);
  const fs::path saved = dir / "holes.strokes.json";
  const ProcessResult run = runEditor({"--mesh", holes.meshPath.string(), "--polycube", holes.polycubePath->string(),
                                       "--levels", std::to_string(kLevels), "--save", saved.string(), "-o", dir.string(),
                                       "--replay", session.write(dir / "holes.replay.json").string()});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const StrokeFile placed = readStrokes(saved);
  ASSERT_EQ(placed.controlPoints.size(), 2u);
  // The file's points lie a little off the surfaces; the clicks' are on them.
  const double radius = double(editor::framingOf(inputs.mesh.loaded.mesh).radius);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_LT(glm::length(placed.controlPoints[k].mesh - content.controlPoints[k].mesh), 0.02 * radius) << k;
    EXPECT_LT(glm::length(placed.controlPoints[k].polycube - content.controlPoints[k].polycube), 0.02 * radius) << k;
  }
  // And the live segmentation of what was saved finds the three tunnels and is valid.
  const std::optional<editor::SegmentationView> view =
      editor::segmentSketch(inputs, editor::Sketch::fromStrokeFile(placed), 1);
  ASSERT_TRUE(view);
  EXPECT_EQ(view->tunnels.size(), 3u);
  EXPECT_TRUE(view->consistent) << view->message;
  expectGolden(dir / "control-points.png", "editor-control-points");
}

}  // namespace
}  // namespace cubist::test

namespace cubist::test {
namespace {

namespace fs = std::filesystem;

// The nearest hit of a ray with P's squares, from the asset's PCUB points alone (not the painting
// library's surface): each base face's corners on P, the face as two triangles (P's squares are
// flat), and (u, v) along its first and last edges.
struct PolycubeHit {
  uint32_t face = 0;
  float u = 0.0f, v = 0.0f;
  glm::vec3 point{0.0f};
};
std::optional<PolycubeHit> hitPolycube(const Asset& asset, const paint::Ray& ray) {
  std::optional<PolycubeHit> best;
  float bestT = std::numeric_limits<float>::max();
  const std::vector<glm::vec3>& p = asset.polycube->positions;
  for (uint32_t f = 0; f < asset.base.quads.size(); ++f) {
    const auto& q = asset.base.quads[f];
    for (const std::array<int, 3> tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      const glm::vec3 a = p[q[tri[0]]], e1 = p[q[tri[1]]] - a, e2 = p[q[tri[2]]] - a;
      const glm::vec3 h = glm::cross(ray.direction, e2);
      const float det = glm::dot(e1, h);
      if (std::abs(det) < 1e-12f) continue;
      const glm::vec3 s = ray.origin - a;
      const float b1 = glm::dot(s, h) / det;
      const glm::vec3 qv = glm::cross(s, e1);
      const float b2 = glm::dot(ray.direction, qv) / det, t = glm::dot(e2, qv) / det;
      if (b1 < -1e-6f || b2 < -1e-6f || b1 + b2 > 1.0f + 1e-6f || t <= 0.0f || t >= bestT) continue;
      bestT = t;
      const glm::vec3 point = ray.origin + t * ray.direction, c0 = p[q[0]];
      const glm::vec3 du = p[q[1]] - c0, dv = p[q[3]] - c0;
      best = PolycubeHit{f, glm::dot(point - c0, du) / glm::dot(du, du), glm::dot(point - c0, dv) / glm::dot(dv, dv), point};
    }
  }
  return best;
}

std::vector<float> readPixels(const fs::path& path, int& width, int& height) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path.string(), &config);
  EXPECT_TRUE(in) << path;
  if (!in) return {};
  width = in->spec().width;
  height = in->spec().height;
  std::vector<float> pixels(std::size_t(width) * height * 4);
  EXPECT_EQ(in->spec().nchannels, 4) << path;
  EXPECT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()));
  return pixels;
}

// The bunny-small strokes baked at --levels 2 (the paint does not depend on the displacement's
// levels), with P's points from the polycube: the bake stores none; the editor takes them from
// --polycube, and so does the test.
Asset bakePaintAsset(const fs::path& dir) {
  BakeSettings baking = settings();
  baking.levels = 2;
  baking.strokesPath = kStrokes;
  baking.mode = BakeMode::Asset;
  baking.outputPath = dir / "bunny.cubist";
  baking.reportPath = dir / "bunny.report.json";
  baking.showProgress = false;
  WarningSink warnings;
  writeBakeOutputs(baking, bake(baking, warnings));
  Asset asset = readAsset(dir / "bunny.cubist");
  paint::attachPolycube(asset, kPolycube, "bunny.cubist");
  return asset;
}

// Where the right pane (P, in the three-quarter view the Paint mode starts in) shows the asset's
// P, and the brush's radius there, from the asset's PCUB points alone.
struct PaintView {
  editor::Framing framing;
  editor::PaneRect pane;
  runtime::PaneCamera camera;
  float radius = 0.0f;
  std::optional<PolycubeHit> hit(const Asset& asset, const glm::dvec2& w) const {
    return hitPolycube(asset, editor::paneRay(w.x, w.y, camera, pane, framing));
  }
};
PaintView paintView(const Asset& asset, const paint::BrushSettings& brush) {
  const paint::PaintSurface p(asset, {paint::SurfaceKind::Polycube, 1.0f}, paint::kDefaultPaintResolution);
  PaintView view;
  view.framing = editor::framingOf(p);
  view.pane = editor::paneRects(kWidth, kHeight)[1];
  view.camera = editor::presetCamera(editor::ViewPreset::ThreeQuarter, view.framing, view.pane.aspect());
  glm::vec3 low(std::numeric_limits<float>::max()), high(-low);
  for (const glm::vec3& x : asset.polycube->positions) {
    low = glm::min(low, x);
    high = glm::max(high, x);
  }
  view.radius = brush.radius * glm::length(high - low);
  return view;
}

// A pointer path: a horizontal line at `y`, every pixel, as far left and right of the pane's
// middle (up to `reach` pixels) as it stays on P and each hit lies within a drag's spacing of the one
// before (so the editor's brush stamps at every hit exactly, and nowhere else); and its hits.
struct PointerStroke {
  std::vector<glm::dvec2> pixels;
  std::vector<PolycubeHit> hits;
};
PointerStroke strokeOnP(const Asset& asset, const PaintView& view, const paint::BrushSettings& brush, double y,
                        int reach = 40) {
  PointerStroke stroke;
  const double cx = view.pane.x + view.pane.width / 2.0;
  for (int direction : {-1, 1}) {
    std::optional<PolycubeHit> before = view.hit(asset, {cx, y});
    for (int i = direction < 0 ? 0 : 1; i <= reach && before; ++i) {
      const glm::dvec2 w(cx + direction * 1.0 * i, y);
      const std::optional<PolycubeHit> hit = view.hit(asset, w);
      if (!hit || glm::length(hit->point - before->point) > 0.9f * brush.spacing * view.radius) break;
      before = hit;
      stroke.pixels.insert(direction < 0 ? stroke.pixels.begin() : stroke.pixels.end(), w);
      stroke.hits.insert(direction < 0 ? stroke.hits.begin() : stroke.hits.end(), *hit);
    }
  }
  return stroke;
}

// The session: N (Paint mode), the first stroke dragged, the second dragged then undone, redone
// and undone again, E; a screenshot; Shift+click at `hide`; a screenshot; V twice (P to M to the
// half-way morph); a screenshot.
editor::Replay paintReplay(const PaintView& view, const PointerStroke& first, const PointerStroke& second,
                           const glm::dvec2& hide) {
  editor::Replay replay;
  replay.width = kWidth;
  replay.height = kHeight;
  const auto frame = [&](glm::dvec2 at, bool left, std::vector<std::string> keys = {}, bool ctrl = false,
                         bool shift = false) {
    editor::ReplayFrame f;
    f.input.mouseX = at.x;
    f.input.mouseY = at.y;
    f.input.buttons = {left, false, false};
    f.input.keysPressed = std::move(keys);
    f.input.ctrl = ctrl;
    f.input.shift = shift;
    replay.frames.push_back(f);
  };
  const auto drag = [&](const std::vector<glm::dvec2>& pixels) {
    frame(pixels.front(), false);
    for (const glm::dvec2& w : pixels) frame(w, true);
    frame(pixels.back(), false);
  };
  const glm::dvec2 corner(view.pane.x + 10.0, view.pane.y + 10.0);
  const auto shoot = [&](const std::string& name) {
    frame(corner, false);
    replay.frames.back().wait = editor::ReplayWait::Idle;  // the panel's segmentation lines settled
    replay.frames.back().screenshot = name;
  };
  frame(corner, false, {"N"});
  drag(first.pixels);
  drag(second.pixels);
  for (const char* key : {"Z", "Y", "Z"}) frame(corner, false, {key}, true);
  frame(corner, false, {"E"});
  shoot("painted-over-p.png");
  frame(hide, false);
  frame(hide, true, {}, false, true);
  frame(hide, false);
  shoot("hidden-cell.png");
  frame(corner, false, {"V"});
  frame(corner, false, {"V"});
  shoot("morph.png");
  return replay;
}

// Every texel of the saved paint against the brush's discs around the stroke's hits on P:
// painted to full strength inside the hardness's share of the radius of a hit, untouched beyond
// the radius of every hit (2% margins for the two ray casts' rounding; the undone stroke left
// nothing); and on M, the paint at each hit's (face, u, v), where the map places P's point.
void expectPaintedDiscs(const Asset& painted, const PointerStroke& stroke, const paint::BrushSettings& brush, float radius) {
  const AssetPaint& paint = *painted.paint;
  const uint32_t r = paint.resolution;
  const std::vector<glm::vec3>& pc = painted.polycube->positions;
  std::size_t inside = 0, outside = 0, paintedTexels = 0;
  std::set<uint32_t> paintedFaces;
  for (uint32_t f = 0; f < painted.base.quads.size(); ++f)
    for (uint32_t j = 0; j <= r; ++j)
      for (uint32_t i = 0; i <= r; ++i) {
        const auto& q = painted.base.quads[f];
        const float u = float(i) / float(r), v = float(j) / float(r);
        const glm::vec3 x = (1 - v) * ((1 - u) * pc[q[0]] + u * pc[q[1]]) + v * ((1 - u) * pc[q[3]] + u * pc[q[2]]);
        float d = std::numeric_limits<float>::max();
        for (const PolycubeHit& h : stroke.hits) d = std::min(d, glm::length(x - h.point));
        const glm::vec4 c = paint_sampling::cubistUnpackPaint(paintWord(paint, f, i, j));
        if (c.a > 0.0f) {
          ++paintedTexels;
          paintedFaces.insert(f);
        }
        if (d < 0.98f * brush.hardness * radius) {
          ++inside;
          EXPECT_NEAR(c.a, brush.opacity, 1.5f / 255.0f) << "face " << f << " texel " << i << ", " << j << " at " << d / radius;
          EXPECT_NEAR(c.r, brush.color.r, 1.5f / 255.0f);
        } else if (d > 1.02f * radius) {
          ++outside;
          EXPECT_EQ(c.a, 0.0f) << "face " << f << " texel " << i << ", " << j << " at " << d / radius << " radii";
        }
      }
  EXPECT_GT(inside, 100u);
  EXPECT_GE(paintedFaces.size(), 3u);
  std::cout << "paint: " << paintedTexels << " texels painted on " << paintedFaces.size() << " faces (" << inside
            << " checked at full strength, " << outside << " checked untouched), brush radius " << radius << "\n";
  for (const PolycubeHit& hit : stroke.hits)
    EXPECT_GT(samplePaint(paint, hit.face, hit.u, hit.v).a, 0.99f) << "face " << hit.face << " at " << hit.u << ", " << hit.v;
}

// No seam: a texel on a base face's edge or corner holds the same word in every face.
void expectSharedTexelsEqual(const Asset& painted) {
  const AssetPaint& paint = *painted.paint;
  const uint32_t r = paint.resolution, perFace = (r + 1) * (r + 1);
  const std::vector<uint32_t> owners = paintTexelOwners(painted.base, r);
  const auto word = [&](std::size_t k) {
    const auto f = uint32_t(k / perFace), local = uint32_t(k % perFace);
    return paintWord(paint, f, local % (r + 1), local / (r + 1));
  };
  std::size_t shared = 0;
  for (std::size_t t = 0; t < owners.size(); ++t)
    if (owners[t] != t) {
      ++shared;
      EXPECT_EQ(word(t), word(owners[t])) << "texel " << t;
    }
  EXPECT_GT(shared, 0u);
}

// The atlas through OpenImageIO's oiiotool: the PNG and the EXR copied value for value, the PNG
// holding the library's atlas of the saved paint exactly.
void expectAtlasRoundTrip(const editor::PaintOutputs& out, const Asset& painted, const fs::path& dir) {
  const paint::PaintAtlas atlas = paint::makePaintAtlas(*painted.paint, uint32_t(painted.base.quads.size()));
  for (const fs::path& image : {out.png, out.exr}) {
    const fs::path copy = dir / ("roundtrip-" + image.filename().string());
    const ProcessResult tool =
        runProgram({CUBIST_OIIOTOOL, "--iconfig", "oiio:UnassociatedAlpha", "1", image.string(), "-o", copy.string()});
    ASSERT_EQ(tool.exitCode, 0) << tool.err;
    int width = 0, height = 0;
    const std::vector<float> a = readPixels(image, width, height), b = readPixels(copy, width, height);
    ASSERT_EQ(width, int(atlas.width));
    ASSERT_EQ(height, int(atlas.height));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << copy << " value " << k;
    if (image == out.png) {
      for (std::size_t k = 0; k < atlas.rgba.size(); ++k) ASSERT_EQ(std::lround(b[k] * 255.0f), long(atlas.rgba[k])) << k;
    }
  }
  EXPECT_TRUE(fs::exists(out.obj) && fs::exists(out.gltf));
}

// Paint mode on an asset baked from the bunny-small strokes (paintReplay): a stroke over P across
// base-face edges, another undone; saved and exported; a cell hidden; the morph shown. The saved
// texels against an independent computation (expectPaintedDiscs), the shared edge texels, three
// goldens, the hidden cell against the one under the pointer, the atlas through oiiotool.
TEST(EditorReplay, PaintsAStrokeOverPOntoTheAssetsTexels) {
  if (!canReplay()) GTEST_SKIP() << "xvfb-run is not installed: no display for the editor's window";
  ASSERT_FALSE(std::string(CUBIST_OIIOTOOL).empty()) << "oiiotool (Debian: openimageio-tools) is needed";
  const fs::path dir = freshDir("paint");
  const Asset asset = bakePaintAsset(dir);
  const paint::BrushSettings brush;  // the editor's brush until its panel changes it
  const PaintView view = paintView(asset, brush);
  const PointerStroke first = strokeOnP(asset, view, brush, view.pane.y + view.pane.height * 0.5);
  const PointerStroke second = strokeOnP(asset, view, brush, view.pane.y + view.pane.height * 0.3, 6);
  ASSERT_GE(first.pixels.size(), 10u) << "the pane's middle shows P";
  ASSERT_GE(second.pixels.size(), 3u);
  std::set<uint32_t> faces;
  for (const PolycubeHit& hit : first.hits) faces.insert(hit.face);
  std::cout << "paint stroke: " << first.pixels.size() << " pixels over " << faces.size() << " base faces\n";
  ASSERT_GE(faces.size(), 3u) << "the stroke crosses base-face edges";

  const glm::dvec2 hide = first.pixels[first.pixels.size() / 2];
  std::ofstream(dir / "paint.replay.json") << paintReplay(view, first, second, hide).json();
  const ProcessResult run = runEditor({"--mesh", kMesh.string(), "--polycube", kPolycube.string(), "--levels", "2",
                                       "--asset", (dir / "bunny.cubist").string(), "-o", dir.string(), "--replay",
                                       (dir / "paint.replay.json").string()});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const glm::ivec3 cell = asset.polycube->squareCell[asset.base.quadSquare[view.hit(asset, hide)->face]];
  EXPECT_NE(run.out.find("cubist-edit: hid cell [" + std::to_string(cell.x) + ", " + std::to_string(cell.y) + ", " +
                         std::to_string(cell.z) + "]"),
            std::string::npos)
      << run.out;

  const editor::PaintOutputs out = editor::paintOutputs(dir);
  const Asset painted = readAsset(out.asset);
  ASSERT_TRUE(painted.paint && painted.polycube);
  ASSERT_EQ(painted.paint->resolution, paint::kDefaultPaintResolution);
  expectPaintedDiscs(painted, first, brush, view.radius);
  expectSharedTexelsEqual(painted);
  expectGolden(dir / "painted-over-p.png", "editor-paint-over-p");
  expectGolden(dir / "hidden-cell.png", "editor-paint-hidden-cell");
  expectGolden(dir / "morph.png", "editor-paint-morph");
  expectAtlasRoundTrip(out, painted, dir);
}

}  // namespace
}  // namespace cubist::test
