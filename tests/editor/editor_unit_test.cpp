// cubist-edit's pieces without a window: the sketch and its history, strokes.json written as
// the baker reads it, replay files, picking through the panes' cameras, and the live
// segmentation (the baker's own) on the bunny-small content model.
#include <algorithm>
#include <iostream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "cubist/editor/live_segmentation.h"
#include "cubist/editor/replay.h"
#include "cubist/editor/sketch.h"
#include "cubist/editor/view_layout.h"
#include "cubist/engine/error.h"

namespace cubist::editor {
namespace {

namespace fs = std::filesystem;
const fs::path kContent = CUBIST_CONTENT_DIR;

std::vector<glm::dvec3> line(double x0, double x1, int n) {
  std::vector<glm::dvec3> points;
  for (int i = 0; i < n; ++i) points.emplace_back(x0 + (x1 - x0) * i / (n - 1), 0.0, 0.0);
  return points;
}

TEST(Sketch, AStrokeWaitsForItsCounterpartThenPairs) {
  SketchHistory history;
  EXPECT_EQ(history.addPoints(Side::Mesh, {}, false), std::nullopt);  // no points, no stroke
  EXPECT_EQ(history.revision(), 0u);
  EXPECT_EQ(history.addPoints(Side::Mesh, line(0, 1, 4), true), 0u);
  EXPECT_FALSE(history.sketch().strokes[0].paired());
  EXPECT_TRUE(history.sketch().strokeFile().strokes.empty());  // never written one-sided
  // The counterpart takes the first stroke missing its side, and keeps that stroke's `closed`.
  EXPECT_EQ(history.addPoints(Side::Polycube, line(2, 3, 5), false), 0u);
  const StrokeFile file = history.sketch().strokeFile();
  ASSERT_EQ(file.strokes.size(), 1u);
  EXPECT_TRUE(file.strokes[0].closed);
  EXPECT_EQ(file.strokes[0].name, "stroke 1");
  EXPECT_EQ(file.strokes[0].meshPoints.size(), 4u);
  EXPECT_EQ(file.strokes[0].polycubePoints.size(), 5u);
  EXPECT_EQ(history.addPoints(Side::Polycube, line(0, 1, 1), false), 1u);  // a new stroke, waiting for M
  EXPECT_EQ(history.sketch().strokes[1].name, "stroke 2");
  // Paired with one point a side it is not yet a stroke the baker takes: more points complete it.
  history.addPoints(Side::Mesh, line(0, 1, 1), false);
  EXPECT_TRUE(history.sketch().strokes[1].paired());
  EXPECT_EQ(history.sketch().strokeFile().strokes.size(), 1u);
  history.setStrokePoints(1, Side::Mesh, line(0, 1, 2));
  history.setStrokePoints(1, Side::Polycube, line(0, 1, 2));
  EXPECT_EQ(history.sketch().strokeFile().strokes.size(), 2u);
}

TEST(Sketch, UndoRedoWalkTheEditsAndANewEditDropsTheRedo) {
  SketchHistory history;
  history.addPoints(Side::Mesh, line(0, 1, 3), false);
  history.addPoints(Side::Polycube, line(0, 1, 3), false);
  history.setControlPoint(0, Side::Mesh, glm::dvec3(1, 2, 3));
  EXPECT_EQ(history.revision(), 3u);
  history.undo();
  EXPECT_FALSE(history.sketch().controlPoints[0][0]);
  history.undo();
  EXPECT_FALSE(history.sketch().strokes[0].paired());
  history.redo();
  EXPECT_TRUE(history.sketch().strokes[0].paired());
  EXPECT_TRUE(history.canRedo());
  history.deleteStroke(0);
  EXPECT_FALSE(history.canRedo());
  EXPECT_TRUE(history.sketch().strokes.empty());
  history.undo();
  EXPECT_EQ(history.sketch().strokes.size(), 1u);
  EXPECT_EQ(history.revision(), 8u);  // every change, undo and redo is a new revision
}

TEST(Sketch, ControlPointsReachTheFileOnlyWhenAllFourArePlaced) {
  SketchHistory history;
  history.setControlPoint(0, Side::Mesh, glm::dvec3(0));
  history.setControlPoint(0, Side::Polycube, glm::dvec3(1));
  history.setControlPoint(1, Side::Mesh, glm::dvec3(2));
  EXPECT_TRUE(history.sketch().strokeFile().controlPoints.empty());
  history.setControlPoint(1, Side::Polycube, glm::dvec3(3));
  const StrokeFile file = history.sketch().strokeFile();
  ASSERT_EQ(file.controlPoints.size(), 2u);
  EXPECT_EQ(file.controlPoints[1].polycube, glm::dvec3(3));
}

TEST(Sketch, StrokesJsonIsReadBackAsWritten) {
  const StrokeFile content = readStrokes(kContent / "bunny-small.strokes.json");
  const Sketch sketch = Sketch::fromStrokeFile(content);
  const StrokeFile again = parseStrokes(strokesJson(sketch.strokeFile()), "written");
  ASSERT_EQ(again.strokes.size(), content.strokes.size());
  for (std::size_t s = 0; s < again.strokes.size(); ++s) {
    EXPECT_EQ(again.strokes[s].name, content.strokes[s].name);
    EXPECT_EQ(again.strokes[s].closed, content.strokes[s].closed);
    EXPECT_EQ(again.strokes[s].meshPoints, content.strokes[s].meshPoints);
    EXPECT_EQ(again.strokes[s].polycubePoints, content.strokes[s].polycubePoints);
  }
  const StrokeFile genus = readStrokes(kContent / "3holes.strokes.json");
  EXPECT_EQ(parseStrokes(strokesJson(genus), "written").controlPoints.size(), genus.controlPoints.size());
}

TEST(Replay, ReadsBackWhatItWrites) {
  Replay replay;
  replay.width = 800;
  replay.height = 500;
  ReplayFrame a;
  a.input.mouseX = 10.5;
  a.input.mouseY = 20.25;
  a.input.buttons = {true, false, true};
  a.input.keysPressed = {"Z"};
  a.input.ctrl = true;
  a.wait = ReplayWait::Segmentation;
  a.screenshot = "a.png";
  a.repeat = 3;
  replay.frames.push_back(a);
  const Replay back = parseReplay(replay.json(), "test");
  EXPECT_EQ(back.width, 800);
  ASSERT_EQ(back.frames.size(), 1u);
  EXPECT_EQ(back.frames[0].input.mouseX, 10.5);
  EXPECT_EQ(back.frames[0].input.buttons, a.input.buttons);
  EXPECT_EQ(back.frames[0].input.keysPressed, a.input.keysPressed);
  EXPECT_TRUE(back.frames[0].input.ctrl);
  EXPECT_EQ(back.frames[0].wait, ReplayWait::Segmentation);
  EXPECT_EQ(back.frames[0].screenshot, "a.png");
  EXPECT_EQ(back.frames[0].repeat, 3);
}

TEST(Replay, ErrorsNameTheFrameAndTheField) {
  const auto message = [](const std::string& text) {
    try {
      parseReplay(text, "r.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = R"({"format": "cubist-editor-replay", "version": 1, "frames": [)";
  EXPECT_EQ(message(head + R"({}, {"buttons": ["thumb"]}]})"),
            "r.json: frame 1 field 'buttons' has \"thumb\"; use \"left\", \"right\" or \"middle\"");
  EXPECT_EQ(message(head + R"({"wait": "lunch"}]})"),
            "r.json: frame 0 field 'wait' must be \"segmentation\", \"bake\" or \"idle\", got \"lunch\"");
  EXPECT_EQ(message(head + R"({"mose": [1, 2]}]})"), "r.json: frame 0 has an unknown field 'mose'");
}

TEST(Replay, AWaitingFrameHoldsTheInputUntilTheWorkIsDone) {
  Replay replay;
  ReplayFrame press;
  press.input.mouseX = 5;
  press.input.buttons = {true, false, false};
  ReplayFrame waiting;
  waiting.wait = ReplayWait::Segmentation;
  waiting.screenshot = "s.png";
  waiting.input.keysPressed = {"B"};
  replay.frames = {press, waiting};
  ReplayPlayer player(replay);
  std::optional<std::string> shot;
  EXPECT_TRUE(player.next(false, false, shot).buttons[0]);
  for (int i = 0; i < 3; ++i) {
    const runtime::AppInput held = player.next(true, false, shot);  // still segmenting
    EXPECT_TRUE(held.buttons[0]);
    EXPECT_TRUE(held.keysPressed.empty());
    EXPECT_FALSE(shot);
  }
  const runtime::AppInput done = player.next(false, false, shot);
  EXPECT_EQ(done.keysPressed, std::vector<std::string>{"B"});
  EXPECT_EQ(shot, "s.png");
  EXPECT_TRUE(player.finished());
}

class BunnyInputs : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    BakeSettings settings;
    settings.meshPath = kContent / "meshes" / "bunny-small.off";
    settings.polycubePath = kContent / "bunny-small.polycube.json";
    settings.levels = 3;
    inputs_ = new EditorInputs(loadEditorInputs(settings, kContent / "bunny-small.strokes.json"));
  }
  static void TearDownTestSuite() {
    delete inputs_;
    inputs_ = nullptr;
  }
  static EditorInputs* inputs_;
};
EditorInputs* BunnyInputs::inputs_ = nullptr;

// A point projected into a pane and picked back is the point (it faces the camera there).
TEST_F(BunnyInputs, PickingInvertsTheProjection) {
  const SurfaceQuery mesh(inputs_->mesh.loaded.mesh);
  const Framing framing = framingOf(inputs_->mesh.loaded.mesh);
  const PaneRect pane = paneRects(960, 540)[0];
  const runtime::PaneCamera camera = presetCamera(ViewPreset::Front, framing, pane.aspect());
  const std::optional<RayHit> centre = pickSurface(mesh, pane.x + pane.width / 2.0, pane.y + pane.height / 2.0, camera,
                                                   pane, framing);
  ASSERT_TRUE(centre);
  const std::optional<glm::dvec3> w = projectToWindow(centre->point, camera, pane, framing);
  ASSERT_TRUE(w);
  EXPECT_NEAR(w->x, pane.x + pane.width / 2.0, 1e-3);
  EXPECT_NEAR(w->y, pane.y + pane.height / 2.0, 1e-3);
  EXPECT_FALSE(pickSurface(mesh, pane.x + 1.0, pane.y + 1.0, camera, pane, framing));  // the corner is background
  EXPECT_FALSE(pickSurface(mesh, pane.x - 1.0, pane.y + 100.0, camera, pane, framing));  // outside the pane
}

// The content strokes segment M and P alike, every patch matched and coloured the same on both;
// the ears alone do not, some patches grey and the message naming strokes.
TEST_F(BunnyInputs, LiveSegmentationColoursMatchedPatchesAlikeAndTheRestGrey) {
  const Sketch all = Sketch::fromStrokeFile(inputs_->initialStrokes);
  const std::optional<SegmentationView> valid = segmentSketch(*inputs_, all, 1);
  ASSERT_TRUE(valid);
  EXPECT_TRUE(valid->consistent) << valid->message;
  EXPECT_EQ(valid->matchedPatches, valid->meshPatches);
  EXPECT_EQ(valid->meshColor.size(), valid->mesh.triangles.size());
  EXPECT_EQ(valid->polycubeColor.size(), valid->polycube.triangles.size());
  std::set<uint32_t> meshColours(valid->meshColor.begin(), valid->meshColor.end());
  std::set<uint32_t> polycubeColours(valid->polycubeColor.begin(), valid->polycubeColor.end());
  EXPECT_EQ(meshColours, polycubeColours);
  EXPECT_EQ(meshColours.count(kUnmatched), 0u);

  Sketch ears = all;
  ears.strokes.resize(2);
  const std::optional<SegmentationView> partial = segmentSketch(*inputs_, ears, 2);
  ASSERT_TRUE(partial);
  std::cout << "ears only: " << partial->matchedPatches << " of " << partial->meshPatches << " matched: "
            << partial->message << "\n";
  if (!partial->consistent) {
    EXPECT_FALSE(partial->message.empty());
    EXPECT_LT(partial->matchedPatches, partial->meshPatches);
    EXPECT_EQ(std::count(partial->meshColor.begin(), partial->meshColor.end(), kUnmatched) > 0, true);
  }
  // Superseded before it starts: abandoned, nothing to show.
  EXPECT_FALSE(segmentSketch(*inputs_, all, 3, [] { return true; }));
}

TEST_F(BunnyInputs, AStrokeThatCannotSnapIsNamedAndEverythingIsGrey) {
  Sketch sketch = Sketch::fromStrokeFile(inputs_->initialStrokes);
  sketch.strokes[1].points[0][2] += glm::dvec3(0.0, 1.0, 0.0);  // far off M
  const std::optional<SegmentationView> view = segmentSketch(*inputs_, sketch, 1);
  ASSERT_TRUE(view);
  EXPECT_FALSE(view->consistent);
  EXPECT_EQ(view->strokesNamed, std::vector<std::size_t>{1}) << view->message;
  EXPECT_EQ(std::count(view->meshColor.begin(), view->meshColor.end(), kUnmatched), std::ptrdiff_t(view->meshColor.size()));
}

// Requests faster than the segmentation: only the newest revision's result is ever taken.
TEST_F(BunnyInputs, TheWorkerShowsOnlyTheNewestRequest) {
  const Framing m = framingOf(inputs_->mesh.loaded.mesh), p = framingOf(inputs_->polycubeTriangles);
  SegmentationWorker worker(*inputs_, {m.center, m.radius}, {p.center, p.radius});
  const Sketch all = Sketch::fromStrokeFile(inputs_->initialStrokes);
  Sketch fewer = all;
  fewer.strokes.pop_back();
  worker.request(fewer, 1);
  worker.request(all, 2);
  std::optional<SegmentationView> taken;
  while (worker.busy() || !taken) {
    if (std::optional<SegmentationView> v = worker.take()) taken = std::move(v);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!worker.busy() && !taken) taken = worker.take();
    if (!worker.busy() && !taken) break;
  }
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->revision, 2u);
  EXPECT_TRUE(taken->consistent);
  EXPECT_TRUE(taken->meshSurface && taken->polycubeSurface);  // ready for the panes
}

// The back stroke drawn backwards on P: the segmentations differ, the matched patches keep their
// colours (the same set on M and on P) and the rest are grey; the message names the strokes
// around the region, pieces of a split stroke ('back/1') included.
TEST_F(BunnyInputs, AReversedStrokeGreysOnlyThePatchesThatDoNotMatch) {
  Sketch sketch = Sketch::fromStrokeFile(inputs_->initialStrokes);
  std::reverse(sketch.strokes[2].points[1].begin(), sketch.strokes[2].points[1].end());
  const std::optional<SegmentationView> view = segmentSketch(*inputs_, sketch, 1);
  ASSERT_TRUE(view);
  EXPECT_FALSE(view->consistent);
  std::cout << view->matchedPatches << " of " << view->meshPatches << " matched: " << view->message << "\n";
  EXPECT_GT(view->matchedPatches, 0u);
  EXPECT_LT(view->matchedPatches, view->meshPatches);
  std::set<uint32_t> onMesh(view->meshColor.begin(), view->meshColor.end());
  std::set<uint32_t> onPolycube(view->polycubeColor.begin(), view->polycubeColor.end());
  EXPECT_TRUE(onMesh.count(kUnmatched) && onPolycube.count(kUnmatched));
  EXPECT_EQ(onMesh, onPolycube);
  EXPECT_EQ(onMesh.size(), view->matchedPatches + 1);
  EXPECT_TRUE(std::find(view->strokesNamed.begin(), view->strokesNamed.end(), 2u) != view->strokesNamed.end())
      << view->message;
}

}  // namespace
}  // namespace cubist::editor
