// cubist-edit's frame loop: input (the window's or a replay's), the tools on M and P, the live
// segmentation and the bake in the background, and the panel.
#include "cubist/editor/editor_app.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include <glm/geometric.hpp>
#include <imgui.h>

#include "cubist/baker/common/surface_query.h"
#include "cubist/editor/live_segmentation.h"
#include "cubist/editor/paint_mode.h"
#include "cubist/editor/replay.h"
#include "cubist/editor/view_layout.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/error.h"
#include "cubist/paint/polycube_link.h"
#include "cubist/runtime/app_window.h"

namespace cubist::editor {
namespace {

static_assert(kUnmatched == runtime::kGreyPatch, "the editor's unmatched patches draw grey");

// A new stroke point every time the pointer has moved this far (pixels) while drawing.
constexpr double kSketchSpacingPixels = 4.0;
// A press within this many pixels of a stroke picks it (Move mode).
constexpr double kPickPixels = 12.0;
constexpr double kOrbitDegreesPerPixel = 0.3;
// The window's surfaces: 0 and 1 the sketch's M and P, 2 the baked base mesh, 3 and 4 the Paint
// mode's M and the slider's surface.
constexpr std::size_t kAssetSurface = 2, kPaintSurfaces = 3;
// The surfaces the V key steps through (the slider takes any weight).
constexpr float kWeightSteps[] = {0.0f, 0.5f, 1.0f};

runtime::PaneSurface paneSurface(const TriangleMesh& mesh, const std::vector<uint32_t>& colours, const Framing& framing) {
  return editor::paneSurface(mesh, colours, framing.center, framing.radius);
}

// The asset's base quads (S_0), coloured by the polycube square each came from.
runtime::PaneSurface assetSurface(const Asset& asset, const Framing& framing) {
  runtime::PaneSurface surface;
  surface.positions = asset.base.positions;
  for (std::size_t q = 0; q < asset.base.quads.size(); ++q) {
    const auto& quad = asset.base.quads[q];
    const uint32_t square = q < asset.base.quadSquare.size() ? asset.base.quadSquare[q] : 0;
    surface.triangles.push_back({quad[0], quad[1], quad[2]});
    surface.triangles.push_back({quad[0], quad[2], quad[3]});
    surface.trianglePatch.insert(surface.trianglePatch.end(), {square, square});
  }
  surface.center = framing.center;
  surface.radius = framing.radius;
  return surface;
}

// The Bake action in the background: the sketch written as strokes.json, then the real bake.
struct BakeJob {
  struct Outcome {
    bool ok = false;
    std::string error;
    std::filesystem::path asset, report, strokes;
    MapMetrics metrics;
    std::size_t baseFaces = 0;
    double seconds = 0.0;
    std::optional<Asset> built;
  };
  std::thread thread;
  std::atomic<bool> running{false};
  std::mutex mutex;
  std::optional<Outcome> finished;
  std::chrono::steady_clock::time_point started;
  std::string stage;  // the bake's stage now running (under `mutex`)

  ~BakeJob() {
    if (thread.joinable()) thread.join();
  }

  void start(BakeSettings settings, const StrokeFile& strokes, const std::filesystem::path& dir) {
    if (running) return;
    if (thread.joinable()) thread.join();
    running = true;
    started = std::chrono::steady_clock::now();
    stage = "starting";  // the thread is not running: no lock needed
    thread = std::thread([this, settings = std::move(settings), strokes, dir]() mutable {
      Outcome outcome;
      try {
        std::filesystem::create_directories(dir);
        outcome.strokes = dir / "edited.strokes.json";
        writeFileAtomically(outcome.strokes, strokesJson(strokes));
        settings.mode = BakeMode::Asset;
        settings.strokesPath = outcome.strokes;
        settings.outputPath = outcome.asset = dir / "edited.cubist";
        settings.reportPath = outcome.report = dir / "edited.report.json";
        settings.showProgress = false;
        settings.onStage = [this](const std::string& name) {
          std::lock_guard lock(mutex);
          stage = name;
        };
        validateBakeSettings(settings);
        WarningSink warnings(stderr);
        BakeResult result = bake(settings, warnings);
        writeBakeOutputs(settings, result);
        outcome.ok = true;
        if (result.map) outcome.metrics = result.map->metrics;
        if (result.asset) {
          outcome.baseFaces = result.asset->base.quads.size();
          outcome.built = std::move(result.asset);
        }
        outcome.seconds = result.totalSeconds;
      } catch (const std::exception& error) {
        outcome.error = error.what();
      }
      std::lock_guard lock(mutex);
      finished = std::move(outcome);
      running = false;
    });
  }

  std::string currentStage() {
    std::lock_guard lock(mutex);
    return stage;
  }

  std::optional<Outcome> take() {
    std::lock_guard lock(mutex);
    std::optional<Outcome> out = std::move(finished);
    finished.reset();
    return out;
  }
};

// A drag in progress: the points of a stroke being drawn, a stroke being moved, or an orbit.
struct Drag {
  enum class Kind { Sketch, Move, Orbit, Paint } kind = Kind::Sketch;
  std::size_t pane = 0;
  std::vector<glm::dvec3> points;      // Sketch
  bool append = false;                 // Sketch with Shift: continues the selected stroke on this side
  double lastX = 0.0, lastY = 0.0;     // Sketch: the last point's pixel; Orbit: the last pixel
  std::size_t stroke = 0;              // Move
  glm::dvec3 grabbed{0.0}, offset{0.0};  // Move: where the stroke was grabbed, how far it moved
};

struct FrameTimes {
  std::vector<double> seconds;
  std::vector<bool> busy;  // the segmentation or the bake was running
  void print(std::ostream& out, bool everyFrame) const {
    double longest = 0.0, longestBusy = 0.0, sum = 0.0;
    std::size_t busyFrames = 0;
    for (std::size_t i = 0; i < seconds.size(); ++i) {
      if (everyFrame) out << "frame " << i << ": " << seconds[i] * 1e3 << " ms" << (busy[i] ? " (working)" : "") << "\n";
      longest = std::max(longest, seconds[i]);
      sum += seconds[i];
      if (busy[i]) {
        longestBusy = std::max(longestBusy, seconds[i]);
        ++busyFrames;
      }
    }
    out << "frames: " << seconds.size() << ", mean " << (seconds.empty() ? 0.0 : sum / double(seconds.size())) * 1e3
        << " ms, longest " << longest * 1e3 << " ms; while segmenting or baking: " << busyFrames
        << " frames, longest " << longestBusy * 1e3 << " ms\n";
  }
};

class Editor {
public:
  explicit Editor(const EditorOptions& options)
      : options_(options),
        inputs_(loadEditorInputs(options.settings, options.strokesPath)),
        queries_{SurfaceQuery(inputs_.mesh.loaded.mesh), SurfaceQuery(inputs_.polycubeTriangles)},
        framings_{framingOf(inputs_.mesh.loaded.mesh), framingOf(inputs_.polycubeTriangles)},
        history_(Sketch::fromStrokeFile(inputs_.initialStrokes)),
        worker_(inputs_, {framings_[0].center, framings_[0].radius}, {framings_[1].center, framings_[1].radius}) {}

  int run(std::optional<Replay> replay);

private:
  void resetCameras(ViewPreset preset, std::optional<std::size_t> only = {});
  void handleKeys(const runtime::AppInput& input, std::optional<std::size_t> hovered);
  void handleMouse(const runtime::AppInput& input, bool interfaceHasMouse);
  void beginDrag(const runtime::AppInput& input, std::size_t pane, bool orbit);
  void continueDrag(const runtime::AppInput& input);
  void endDrag();
  void pickStroke(std::size_t pane, double x, double y);
  void updateSegmentation(runtime::AppWindow& window);
  void updateBake(runtime::AppWindow& window);
  void save();
  void startBake();
  void drawPanel();
  void drawPaintPanel();
  // Of the paint (canvas snapshots) in Paint mode, else of the sketch.
  void undo(bool painting) {
    if (painting) paint_->undo();
    else if (history_.canUndo()) history_.undo();
  }
  void redo(bool painting) {
    if (painting) paint_->redo();
    else if (history_.canRedo()) history_.redo();
  }
  void enterPaint();
  void beginPaint(const runtime::AppInput& input, std::size_t pane);
  void exportPaint();
  void updatePaint(runtime::AppWindow& window);
  const Framing& framing(std::size_t pane) const {
    return mode_ == EditorMode::Paint ? paintFramings_[pane] : framings_[pane];
  }
  void drawOverlays();
  void drawPolyline(ImDrawList* list, std::size_t pane, const std::vector<glm::dvec3>& points, bool closed, ImU32 colour,
                    float thickness) const;
  std::filesystem::path savePath() const;
  std::optional<std::size_t> paneAt(double x, double y) const;

  const EditorOptions& options_;
  EditorInputs inputs_;
  std::array<SurfaceQuery, 2> queries_;
  std::array<Framing, 2> framings_;
  std::array<PaneRect, 2> panes_{};
  std::array<runtime::PaneCamera, 2> cameras_{};
  bool linked_ = true, wireframe_ = false, showAsset_ = false, closedNext_ = false;
  EditorMode mode_ = EditorMode::Sketch;
  std::size_t controlPoint_ = 0;
  SketchHistory history_;
  SegmentationWorker worker_;
  uint64_t requested_ = UINT64_MAX;
  std::optional<SegmentationView> shown_;
  std::optional<std::size_t> selected_;
  std::optional<Drag> drag_;
  std::array<bool, 3> buttonsBefore_{false, false, false};
  BakeJob bake_;
  std::optional<BakeJob::Outcome> baked_;
  std::string status_;
  bool quit_ = false;
  // The Paint mode's document, made on entering it from the last bake's asset or --asset.
  std::unique_ptr<PaintSession> paint_;
  std::array<Framing, 2> paintFramings_{};
  uint64_t paintShown_ = UINT64_MAX, paintGeometryShown_ = UINT64_MAX;
  // The panes' recolouring after stamps (the colours; their upload, which first waits for the
  // frame in flight), printed after a replay.
  std::size_t recolours_ = 0;
  double colourSeconds_ = 0.0, uploadSeconds_ = 0.0;
};

std::optional<std::size_t> Editor::paneAt(double x, double y) const {
  for (std::size_t p = 0; p < 2; ++p)
    if (panes_[p].contains(x, y)) return p;
  return std::nullopt;
}

void Editor::resetCameras(ViewPreset preset, std::optional<std::size_t> only) {
  for (std::size_t p = 0; p < 2; ++p)
    if (!only || *only == p || linked_) cameras_[p] = presetCamera(preset, framing(p), panes_[p].aspect());
}

std::filesystem::path Editor::savePath() const {
  if (options_.savePath) return *options_.savePath;
  if (options_.strokesPath) return *options_.strokesPath;
  return options_.outputDir / "edited.strokes.json";
}

void Editor::save() {
  const StrokeFile file = history_.sketch().strokeFile();
  const std::size_t waiting = history_.sketch().strokes.size() - file.strokes.size();  // incomplete
  writeFileAtomically(savePath(), strokesJson(file));
  status_ = "saved " + std::to_string(file.strokes.size()) + " strokes to " + savePath().string();
  if (waiting > 0) status_ += " (" + std::to_string(waiting) + " incomplete left out)";
  std::cout << "cubist-edit: " << status_ << "\n";
}

void Editor::startBake() {
  if (bake_.running) return;
  bake_.start(options_.settings, history_.sketch().strokeFile(), options_.outputDir);
  status_ = "baking...";
}

void Editor::handleKeys(const runtime::AppInput& input, std::optional<std::size_t> hovered) {
  const bool painting = mode_ == EditorMode::Paint && paint_;
  for (const std::string& key : input.keysPressed) {
    if (input.ctrl && key == "Z" && !input.shift) undo(painting);
    else if (input.ctrl && (key == "Y" || (key == "Z" && input.shift))) redo(painting);
    else if (input.ctrl && key == "S") save();
    else if (input.ctrl) continue;
    else if (key.size() == 1 && presetForKey(key[0])) resetCameras(*presetForKey(key[0]), hovered);
    else if (key == "L") linked_ = !linked_;
    else if (key == "O") closedNext_ = !closedNext_;
    else if (key == "W") wireframe_ = !wireframe_;
    else if (key == "A") showAsset_ = !showAsset_ && baked_ && baked_->built;
    else if (key == "S") mode_ = EditorMode::Sketch;
    else if (key == "M") mode_ = EditorMode::Move;
    else if (key == "P") mode_ = EditorMode::ControlPoints;
    else if (key == "B") startBake();
    else if (key == "N") enterPaint();
    else if (key == "V" && painting) {
      const float* next = std::upper_bound(std::begin(kWeightSteps), std::end(kWeightSteps), paint_->weight());
      paint_->setWeight(next == std::end(kWeightSteps) ? kWeightSteps[0] : *next);
    } else if (key == "H" && painting) paint_->showAllCells();
    else if (key == "E" && painting) exportPaint();
    else if (key == "Tab" && !history_.sketch().strokes.empty())
      selected_ = selected_ ? (*selected_ + 1) % history_.sketch().strokes.size() : 0;
    else if ((key == "Delete" || key == "Backspace") && selected_) {
      history_.deleteStroke(*selected_);
      selected_.reset();
    } else if (key == "Escape" && !options_.replay) quit_ = true;
  }
}

void Editor::pickStroke(std::size_t pane, double x, double y) {
  double best = kPickPixels;
  std::optional<std::size_t> picked;
  const Sketch& sketch = history_.sketch();
  for (std::size_t s = 0; s < sketch.strokes.size(); ++s)
    for (const glm::dvec3& p : sketch.strokes[s].points[pane]) {
      const std::optional<glm::dvec3> w = projectToWindow(p, cameras_[pane], panes_[pane], framings_[pane]);
      if (!w) continue;
      const double d = std::hypot(w->x - x, w->y - y);
      if (d < best) {
        best = d;
        picked = s;
      }
    }
  selected_ = picked;
}

void Editor::beginDrag(const runtime::AppInput& input, std::size_t pane, bool orbit) {
  Drag drag;
  drag.pane = pane;
  drag.lastX = input.mouseX;
  drag.lastY = input.mouseY;
  if (orbit) {
    drag.kind = Drag::Kind::Orbit;
    drag_ = drag;
    return;
  }
  if (mode_ == EditorMode::Paint) return beginPaint(input, pane);
  const std::optional<RayHit> hit =
      pickSurface(queries_[pane], input.mouseX, input.mouseY, cameras_[pane], panes_[pane], framings_[pane]);
  const Side side = pane == 0 ? Side::Mesh : Side::Polycube;
  if (mode_ == EditorMode::Sketch && hit) {
    drag.kind = Drag::Kind::Sketch;
    drag.append = input.shift && selected_ && !history_.sketch().strokes[*selected_].points[pane].empty();
    drag.points.push_back(hit->point);
    drag_ = drag;
  } else if (mode_ == EditorMode::ControlPoints && hit) {
    history_.setControlPoint(controlPoint_, side, hit->point);
    if (pane == 1) controlPoint_ = 1 - controlPoint_;
  } else if (mode_ == EditorMode::Move) {
    pickStroke(pane, input.mouseX, input.mouseY);
    if (selected_ && hit && !history_.sketch().strokes[*selected_].points[pane].empty()) {
      drag.kind = Drag::Kind::Move;
      drag.stroke = *selected_;
      drag.grabbed = hit->point;
      drag_ = drag;
    }
  }
}

void Editor::continueDrag(const runtime::AppInput& input) {
  Drag& drag = *drag_;
  if (drag.kind == Drag::Kind::Orbit) {
    const float dx = float(input.mouseX - drag.lastX), dy = float(input.mouseY - drag.lastY);
    for (std::size_t p = 0; p < 2; ++p)
      if (linked_ || p == drag.pane) {
        cameras_[p].azimuthDegrees -= dx * float(kOrbitDegreesPerPixel);
        cameras_[p].elevationDegrees =
            std::clamp(cameras_[p].elevationDegrees + dy * float(kOrbitDegreesPerPixel), -89.0f, 89.0f);
      }
    drag.lastX = input.mouseX;
    drag.lastY = input.mouseY;
    return;
  }
  if (drag.kind == Drag::Kind::Paint) {
    // Every frame the pointer is on the surface: the brush drags on from its last stamp.
    const std::size_t p = drag.pane;
    const paint::Ray ray = paneRay(input.mouseX, input.mouseY, cameras_[p], panes_[p], framing(p));
    if (const std::optional<paint::SurfaceHit> hit = paint_->pick(p, ray)) paint_->continueStroke(p, hit->point);
    return;
  }
  if (std::hypot(input.mouseX - drag.lastX, input.mouseY - drag.lastY) < kSketchSpacingPixels) return;
  const std::optional<RayHit> hit = pickSurface(queries_[drag.pane], input.mouseX, input.mouseY, cameras_[drag.pane],
                                                panes_[drag.pane], framings_[drag.pane]);
  if (!hit) return;  // off the surface: the stroke resumes where the pointer comes back onto it
  drag.lastX = input.mouseX;
  drag.lastY = input.mouseY;
  if (drag.kind == Drag::Kind::Sketch) drag.points.push_back(hit->point);
  if (drag.kind == Drag::Kind::Move) drag.offset = hit->point - drag.grabbed;
}

void Editor::endDrag() {
  const Drag drag = *drag_;
  drag_.reset();
  const Side side = drag.pane == 0 ? Side::Mesh : Side::Polycube;
  if (drag.kind == Drag::Kind::Sketch && drag.append) {
    // A stroke no single view shows whole (a loop around an ear) is drawn in pieces, the
    // camera turned between them; the baker joins consecutive points by shortest paths.
    std::vector<glm::dvec3> points = history_.sketch().strokes[*selected_].points[drag.pane];
    points.insert(points.end(), drag.points.begin(), drag.points.end());
    history_.setStrokePoints(*selected_, side, std::move(points));
  } else if (drag.kind == Drag::Kind::Sketch) {
    if (const std::optional<std::size_t> stroke = history_.addPoints(side, drag.points, closedNext_)) {
      selected_ = stroke;
      closedNext_ = false;
    }
  } else if (drag.kind == Drag::Kind::Move && glm::length(drag.offset) > 0.0) {
    // Moved rigidly, then each point back onto the surface (the closest point).
    std::vector<glm::dvec3> moved;
    for (const glm::dvec3& p : history_.sketch().strokes[drag.stroke].points[drag.pane])
      if (const std::optional<SurfacePoint> on = queries_[drag.pane].closestPoint(p + drag.offset)) moved.push_back(on->point);
    history_.setStrokePoints(drag.stroke, side, std::move(moved));
  }
}

// Paint mode needs an asset: the last bake's, else --asset's, with P's points from --polycube
// where it has none. The document lasts until a new bake replaces it.
void Editor::enterPaint() {
  if (!paint_) {
    std::string name;
    try {
      std::optional<Asset> asset;
      if (baked_ && baked_->built) {
        asset = *baked_->built;
        name = baked_->asset.string();
      } else if (options_.assetPath) {
        asset = readAsset(*options_.assetPath);
        name = options_.assetPath->string();
      } else {
        status_ = "Paint needs an asset: bake first (B), or open one with --asset";
        return;
      }
      // The bake does not store P's points; the polycube it was baked from gives them.
      if (!asset->polycube && options_.settings.polycubePath)
        paint::attachPolycube(*asset, *options_.settings.polycubePath, name);
      paint_ = std::make_unique<PaintSession>(std::move(*asset), name);
    } catch (const std::exception& error) {
      status_ = std::string("cannot paint: ") + error.what();
      std::cout << "cubist-edit: " << status_ << "\n";
      return;
    }
    paintFramings_ = {framingOf(paint_->surface(0)), framingOf(paint_->surface(1))};
    paintShown_ = paintGeometryShown_ = UINT64_MAX;
    std::cout << "cubist-edit: painting " << name << ": " << paint_->asset().base.quads.size() << " faces, "
              << paint_->canvas().resolution() << " x " << paint_->canvas().resolution() << " texel cells a face\n";
  }
  mode_ = EditorMode::Paint;
}

// A left press in Paint mode: with Shift it hides the polycube cell under the pointer, else the
// brush's first stamp where the pointer's ray meets the pane's surface.
void Editor::beginPaint(const runtime::AppInput& input, std::size_t pane) {
  if (!paint_) return;
  const paint::Ray ray = paneRay(input.mouseX, input.mouseY, cameras_[pane], panes_[pane], framing(pane));
  if (input.shift) {
    if (const std::optional<glm::ivec3> cell = paint_->hideCellAt(pane, ray)) {
      status_ = "hid cell [" + std::to_string(cell->x) + ", " + std::to_string(cell->y) + ", " + std::to_string(cell->z) +
                "] (H shows all)";
      std::cout << "cubist-edit: " << status_ << "\n";
    }
    return;
  }
  const std::optional<paint::SurfaceHit> hit = paint_->pick(pane, ray);
  if (!hit) return;
  paint_->beginStroke(pane, hit->point);
  Drag drag;
  drag.kind = Drag::Kind::Paint;
  drag.pane = pane;
  drag_ = drag;
}

void Editor::exportPaint() {
  try {
    const PaintOutputs out = paint_->save(options_.outputDir);
    // File names in the panel (replays' screenshots do not depend on the folder), paths printed.
    status_ = "saved " + out.asset.filename().string() + ", exported " + out.png.filename().string() + ", " +
              out.exr.filename().string() + ", " + out.obj.filename().string() + ", " + out.gltf.filename().string();
    std::cout << "cubist-edit: saved " << out.asset.string() << " and exported its paint beside it\n";
  } catch (const std::exception& error) {
    status_ = std::string("export failed: ") + error.what();
    std::cout << "cubist-edit: " << status_ << "\n";
  }
}

// The paint panes follow the document: a new surface or hidden cells rebuild their geometry, a
// stamp only recolours their triangles (one vertex upload, the renderers kept).
void Editor::updatePaint(runtime::AppWindow& window) {
  if (!paint_ || mode_ != EditorMode::Paint) return;
  if (paintGeometryShown_ != paint_->geometryRevision()) {
    for (std::size_t p = 0; p < 2; ++p) window.setSurface(kPaintSurfaces + p, paint_->displaySurface(p));
    paintGeometryShown_ = paint_->geometryRevision();
    paintShown_ = paint_->paintRevision();
  } else if (paintShown_ != paint_->paintRevision()) {
    const auto start = std::chrono::steady_clock::now();
    const std::array<std::vector<uint32_t>, 2> colors = {paint_->displayColors(0), paint_->displayColors(1)};
    const auto computed = std::chrono::steady_clock::now();
    for (std::size_t p = 0; p < 2; ++p) window.setSurfaceColors(kPaintSurfaces + p, colors[p]);
    paintShown_ = paint_->paintRevision();
    const auto seconds = [](auto from, auto to) { return std::chrono::duration<double>(to - from).count(); };
    ++recolours_;
    colourSeconds_ += seconds(start, computed);
    uploadSeconds_ += seconds(computed, std::chrono::steady_clock::now());
  }
}

void Editor::drawPaintPanel() {
  ImGui::Separator();
  if (!paint_) return;
  float weight = paint_->weight();
  ImGui::TextUnformatted("right pane's surface (V): M 0, P 1");
  ImGui::SliderFloat("##surface", &weight, 0.0f, 1.0f, "%.2f");
  if (ImGui::IsItemDeactivatedAfterEdit()) paint_->setWeight(weight);
  paint::BrushSettings& brush = paint_->brush;
  ImGui::SliderFloat("radius", &brush.radius, 0.002f, 0.2f, "%.3f", ImGuiSliderFlags_Logarithmic);
  ImGui::ColorEdit3("colour", &brush.color.x);
  ImGui::SliderFloat("hardness", &brush.hardness, 0.0f, 1.0f, "%.2f");
  ImGui::SliderFloat("opacity", &brush.opacity, 0.0f, 1.0f, "%.2f");
  ImGui::Text("paint %u x %u a face, %zu cells hidden", paint_->canvas().resolution(), paint_->canvas().resolution(),
              paint_->hiddenCellCount());
  ImGui::TextUnformatted("Shift+click hides a cell, H shows all");
  if (ImGui::Button("Show cells")) paint_->showAllCells();
  ImGui::SameLine();
  if (ImGui::Button("Save + export (E)")) exportPaint();
}

void Editor::handleMouse(const runtime::AppInput& input, bool interfaceHasMouse) {
  const std::optional<std::size_t> pane = paneAt(input.mouseX, input.mouseY);
  const bool leftPressed = input.buttons[0] && !buttonsBefore_[0];
  const bool rightPressed = input.buttons[1] && !buttonsBefore_[1];
  if (drag_) {
    const bool held = drag_->kind == Drag::Kind::Orbit ? input.buttons[1] : input.buttons[0];
    if (held)
      continueDrag(input);
    else
      endDrag();
  } else if (!interfaceHasMouse && pane && (leftPressed || rightPressed)) {
    beginDrag(input, *pane, rightPressed);
  }
  if (!interfaceHasMouse && pane && input.wheel != 0.0)
    for (std::size_t p = 0; p < 2; ++p)
      if (linked_ || p == *pane) cameras_[p].distance *= float(std::pow(0.9, input.wheel));
  buttonsBefore_ = input.buttons;
}

void Editor::updateSegmentation(runtime::AppWindow& window) {
  if (requested_ != history_.revision()) {
    requested_ = history_.revision();
    worker_.request(history_.sketch(), requested_);
  }
  std::optional<SegmentationView> view = worker_.take();
  if (!view) return;
  window.setSurface(0, *view->meshSurface);
  window.setSurface(1, *view->polycubeSurface);
  shown_ = std::move(view);
}

void Editor::updateBake(runtime::AppWindow& window) {
  std::optional<BakeJob::Outcome> outcome = bake_.take();
  if (!outcome) return;
  baked_ = std::move(outcome);
  if (baked_->ok) {
    status_ = "baked " + baked_->asset.string();
    std::cout << "cubist-edit: baked " << baked_->asset.string() << ": " << baked_->baseFaces << " base faces, angle "
              << baked_->metrics.angleDistortion << ", area " << baked_->metrics.areaDistortion << ", Hausdorff "
              << baked_->metrics.hausdorff << ", flipped " << baked_->metrics.flippedElements << "\n";
    if (baked_->built) window.setSurface(kAssetSurface, assetSurface(*baked_->built, framings_[1]));
    // The next Paint mode paints the new asset.
    const bool painting = mode_ == EditorMode::Paint;
    paint_.reset();
    if (painting) enterPaint();
  } else {
    status_ = "bake failed: " + baked_->error;
    std::cout << "cubist-edit: the bake failed: " << baked_->error << "\n";
  }
}

void Editor::drawPanel() {
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(kPanelWidth), ImGui::GetIO().DisplaySize.y), ImGuiCond_Always);
  ImGui::Begin("cubist-edit", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  int mode = int(mode_);
  ImGui::TextUnformatted("Mode (S, M, P)");
  ImGui::RadioButton("Sketch", &mode, int(EditorMode::Sketch));
  ImGui::SameLine();
  ImGui::RadioButton("Move", &mode, int(EditorMode::Move));
  ImGui::SameLine();
  ImGui::RadioButton("Points", &mode, int(EditorMode::ControlPoints));
  ImGui::RadioButton("Paint (N)", &mode, int(EditorMode::Paint));
  if (EditorMode(mode) == EditorMode::Paint && mode_ != EditorMode::Paint) enterPaint();
  else mode_ = EditorMode(mode);
  ImGui::Checkbox("next stroke closed (O)", &closedNext_);
  ImGui::Checkbox("cameras linked (L)", &linked_);
  if (mode_ == EditorMode::ControlPoints) {
    int k = int(controlPoint_);
    ImGui::RadioButton("point 1", &k, 0);
    ImGui::SameLine();
    ImGui::RadioButton("point 2", &k, 1);
    controlPoint_ = std::size_t(k);
  }
  if (mode_ == EditorMode::Paint) drawPaintPanel();
  ImGui::Separator();
  const bool painting = mode_ == EditorMode::Paint && paint_;
  if (ImGui::Button("Undo")) undo(painting);
  ImGui::SameLine();
  if (ImGui::Button("Redo")) redo(painting);
  ImGui::SameLine();
  if (ImGui::Button("Save")) save();
  ImGui::SameLine();
  if (ImGui::Button(bake_.running ? "Baking..." : "Bake")) startBake();
  ImGui::Separator();
  const Sketch& sketch = history_.sketch();
  for (std::size_t s = 0; s < sketch.strokes.size(); ++s) {
    const SketchStroke& stroke = sketch.strokes[s];
    std::string label = stroke.name + (stroke.closed ? " (closed)" : "");
    if (!stroke.paired()) label += stroke.points[0].empty() ? " - draw it on M" : " - draw it on P";
    else if (!stroke.complete()) label += " - too few points (Shift-drag adds)";
    if (ImGui::Selectable((label + "##" + std::to_string(s)).c_str(), selected_ == s)) selected_ = s;
  }
  if (selected_ && *selected_ < sketch.strokes.size() && ImGui::Button("Delete stroke")) {
    history_.deleteStroke(*selected_);
    selected_.reset();
  }
  ImGui::Separator();
  if (worker_.busy()) ImGui::TextUnformatted("segmenting...");
  if (shown_) {
    ImGui::Text("patches: %zu of %zu matched (P: %zu)", shown_->matchedPatches, shown_->meshPatches,
                shown_->polycubePatches);
    if (!shown_->tunnels.empty()) ImGui::Text("tunnel loops: %zu", shown_->tunnels.size());
    ImGui::TextUnformatted(shown_->consistent ? "segmentation: valid" : "segmentation: not yet valid");
    if (!shown_->message.empty()) ImGui::TextWrapped("%s", shown_->message.c_str());
  }
  if (bake_.running)
    ImGui::Text("baking: %s, %.0f s", bake_.currentStage().c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - bake_.started).count());
  if (baked_ && baked_->ok)
    ImGui::Text("bake: %zu faces, angle %.3f, area %.3f,\nHausdorff %.5f, %zu flipped (A: show)", baked_->baseFaces,
                baked_->metrics.angleDistortion, baked_->metrics.areaDistortion, baked_->metrics.hausdorff,
                baked_->metrics.flippedElements);
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
  ImGui::End();
}

// Only the runs of points the pane's camera sees (the first surface point under their pixel),
// so a stroke behind the body does not show through it.
void Editor::drawPolyline(ImDrawList* list, std::size_t pane, const std::vector<glm::dvec3>& points, bool closed,
                          ImU32 colour, float thickness) const {
  const double near = 0.01 * double(framings_[pane].radius);
  std::vector<ImVec2> run;
  std::vector<std::vector<ImVec2>> runs;
  bool allVisible = true;
  for (const glm::dvec3& p : points) {
    const std::optional<glm::dvec3> w = projectToWindow(p, cameras_[pane], panes_[pane], framings_[pane]);
    const std::optional<RayHit> hit =
        w ? pickSurface(queries_[pane], w->x, w->y, cameras_[pane], panes_[pane], framings_[pane]) : std::nullopt;
    if (w && (!hit || glm::length(hit->point - p) < near)) {
      run.emplace_back(float(w->x), float(w->y));
      continue;
    }
    allVisible = false;
    if (!run.empty()) runs.push_back(std::move(run));
    run.clear();
  }
  if (!run.empty()) runs.push_back(std::move(run));
  for (const std::vector<ImVec2>& r : runs)
    if (r.size() >= 2) list->AddPolyline(r.data(), int(r.size()), colour, closed && allVisible, thickness);
}

void Editor::drawOverlays() {
  if (mode_ == EditorMode::Paint) return;  // the strokes lie on M and P, not on the asset's surfaces
  ImDrawList* list = ImGui::GetBackgroundDrawList();
  const Sketch& sketch = history_.sketch();
  const auto named = [&](std::size_t s) {
    return shown_ && std::find(shown_->strokesNamed.begin(), shown_->strokesNamed.end(), s) != shown_->strokesNamed.end();
  };
  for (std::size_t pane = 0; pane < 2; ++pane) {
    if (pane == 1 && showAsset_) continue;
    const PaneRect& r = panes_[pane];
    list->PushClipRect(ImVec2(float(r.x), float(r.y)), ImVec2(float(r.x + r.width), float(r.y + r.height)));
    for (std::size_t s = 0; s < sketch.strokes.size(); ++s) {
      const SketchStroke& stroke = sketch.strokes[s];
      ImU32 colour = selected_ == s ? IM_COL32(255, 230, 40, 255) : IM_COL32(250, 250, 250, 255);
      if (!stroke.complete()) colour = IM_COL32(255, 150, 40, 255);
      if (named(s)) colour = IM_COL32(255, 60, 60, 255);
      const bool moving = drag_ && drag_->kind == Drag::Kind::Move && drag_->stroke == s && drag_->pane == pane;
      // The baker's paths once the segmentation of this very sketch is shown (and the strokes
      // snapped); otherwise the points joined by straight lines.
      bool drawn = false;
      if (!moving && shown_ && shown_->revision == history_.revision())
        for (const SegmentationView::StrokePiece& piece : shown_->strokePieces)
          if (piece.stroke == s) {
            drawPolyline(list, pane, piece.points[pane], piece.closed, colour, 2.5f);
            drawn = true;
          }
      if (drawn) continue;
      std::vector<glm::dvec3> points = stroke.points[pane];
      if (moving)
        for (glm::dvec3& p : points) p += drag_->offset;
      drawPolyline(list, pane, points, stroke.closed, colour, 2.5f);
    }
    if (shown_)
      for (const auto& loop : shown_->tunnels) drawPolyline(list, pane, loop[pane], true, IM_COL32(60, 230, 230, 255), 2.0f);
    if (drag_ && drag_->kind == Drag::Kind::Sketch && drag_->pane == pane)
      drawPolyline(list, pane, drag_->points, closedNext_, IM_COL32(120, 220, 255, 255), 2.5f);
    for (std::size_t k = 0; k < 2; ++k)
      if (const auto& point = sketch.controlPoints[k][pane])
        if (const auto w = projectToWindow(*point, cameras_[pane], panes_[pane], framings_[pane])) {
          list->AddCircleFilled(ImVec2(float(w->x), float(w->y)), 6.0f, IM_COL32(255, 40, 200, 255));
          list->AddText(ImVec2(float(w->x) + 8, float(w->y) - 8), IM_COL32(255, 255, 255, 255), k == 0 ? "1" : "2");
        }
    // The baker's message beside the first stroke it names, on both surfaces.
    if (shown_ && !shown_->strokesNamed.empty() && shown_->strokesNamed.front() < sketch.strokes.size()) {
      const std::vector<glm::dvec3>& at = sketch.strokes[shown_->strokesNamed.front()].points[pane];
      if (!at.empty())
        if (const auto w = projectToWindow(at.front(), cameras_[pane], panes_[pane], framings_[pane])) {
          const ImVec2 place(float(w->x) + 10, float(w->y) + 10);
          const float wrap = float(r.x + r.width) - place.x - 10;
          const ImVec2 size = ImGui::CalcTextSize(shown_->message.c_str(), nullptr, false, wrap);
          list->AddRectFilled(place, ImVec2(place.x + size.x + 6, place.y + size.y + 4), IM_COL32(40, 0, 0, 210));
          list->AddText(nullptr, 0.0f, ImVec2(place.x + 3, place.y + 2), IM_COL32(255, 210, 210, 255),
                        shown_->message.c_str(), nullptr, wrap);
        }
    }
    list->PopClipRect();
  }
}

int Editor::run(std::optional<Replay> replay) {
  std::optional<ReplayPlayer> player;
  runtime::AppWindowOptions windowOptions;
  windowOptions.title = "cubist-edit";
  windowOptions.width = uint32_t(options_.width);
  windowOptions.height = uint32_t(options_.height);
  windowOptions.gpu = options_.gpu;
  if (replay) {
    windowOptions.width = uint32_t(replay->width);
    windowOptions.height = uint32_t(replay->height);
    windowOptions.screenshots = true;
    player.emplace(std::move(*replay));
  }
  std::filesystem::create_directories(options_.outputDir);
  runtime::AppWindow window(windowOptions);
  panes_ = paneRects(window.width(), window.height());
  resetCameras(ViewPreset::ThreeQuarter);
  window.setSurface(0, paneSurface(inputs_.mesh.loaded.mesh, {}, framings_[0]));
  window.setSurface(1, paneSurface(inputs_.polycubeTriangles, {}, framings_[1]));
  FrameTimes times;
  auto last = std::chrono::steady_clock::now();
  while (!quit_ && !window.shouldClose() && !(player && player->finished())) {
    std::optional<std::string> screenshot;
    const bool segmenting = worker_.busy() || requested_ != history_.revision();
    const runtime::AppInput input = player ? player->next(segmenting, bake_.running, screenshot) : window.pollInput();
    if (player) window.pollInput();  // keeps the window responsive; its own input is ignored
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    const bool interfaceHasMouse = window.beginFrame(input, dt);
    panes_ = paneRects(window.width(), window.height());
    const bool paintingBefore = mode_ == EditorMode::Paint;
    handleKeys(input, paneAt(input.mouseX, input.mouseY));
    if (paintingBefore != (mode_ == EditorMode::Paint)) resetCameras(ViewPreset::ThreeQuarter);
    handleMouse(input, interfaceHasMouse && !drag_);
    updateSegmentation(window);
    updateBake(window);
    drawPanel();
    if (paintingBefore != (mode_ == EditorMode::Paint)) resetCameras(ViewPreset::ThreeQuarter);
    updatePaint(window);
    drawOverlays();
    std::vector<runtime::Pane> panes;
    const bool painting = mode_ == EditorMode::Paint;
    for (std::size_t p = 0; p < 2; ++p) {
      const std::size_t surface = painting ? kPaintSurfaces + p : p == 1 && showAsset_ ? kAssetSurface : p;
      panes.push_back(
          {surface, panes_[p].x, panes_[p].y, panes_[p].width, panes_[p].height, cameras_[p], true, wireframe_, painting});
    }
    window.endFrame(panes, screenshot ? std::optional(options_.outputDir / *screenshot) : std::nullopt);
    times.seconds.push_back(dt);
    times.busy.push_back(segmenting || bake_.running);
  }
  if (bake_.thread.joinable()) bake_.thread.join();
  if (player) times.print(std::cout, options_.printFrameTimes);
  if (player && recolours_ > 0)
    std::cout << "paint: " << recolours_ << " recolourings of the panes, mean " << colourSeconds_ / double(recolours_) * 1e3
              << " ms for the colours, " << uploadSeconds_ / double(recolours_) * 1e3
              << " ms for the upload (with the wait for the frame in flight)\n";
  return 0;
}

}  // namespace

int runEditor(const EditorOptions& options) {
  // A bad replay fails before the inputs load and before any window or file is made.
  std::optional<Replay> replay;
  if (options.replay) replay = readReplay(*options.replay);
  Editor editor(options);
  return editor.run(std::move(replay));
}

}  // namespace cubist::editor
