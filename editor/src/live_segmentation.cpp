#include "cubist/editor/live_segmentation.h"

#include <chrono>

#include "cubist/baker/pipeline/bake_inputs.h"
#include "cubist/engine/error.h"

namespace cubist::editor {

EditorInputs loadEditorInputs(const BakeSettings& settings, const std::optional<std::filesystem::path>& strokesPath) {
  EditorInputs inputs;
  inputs.settings = settings;
  WarningSink warnings;
  std::string automaticStrokesJson;
  if (!settings.polycubePath) {
    // The automatic polycube and its strokes exactly as a zero-input bake's --check-inputs.
    BakeSettings check = settings;
    check.mode = BakeMode::CheckInputs;
    check.strokesPath.reset();
    check.showProgress = false;
    BakeResult loaded = bake(check, warnings);
    inputs.mesh = std::move(loaded.mesh);
    inputs.polycube = std::move(loaded.polycube);
    automaticStrokesJson = std::move(loaded.automaticStrokesJson);
  } else {
    // Not through bake(): its stroke stage refuses a genus > 0 mesh without control points,
    // which is where a sketch starts.
    inputs.mesh = loadMeshStage(settings, settings.meshPath);
    inputs.polycube = loadPolycubeStage(settings, inputs.mesh, warnings);
  }
  inputs.polycubeTriangles = triangulate(inputs.polycube.mapSurface.mesh);
  inputs.genus = inputs.mesh.loaded.report.genus;
  inputs.mapOptions = mapOptionsFor(settings, inputs.polycube.mapPolycube);
  if (strokesPath)
    inputs.initialStrokes = readStrokes(*strokesPath);
  else if (!automaticStrokesJson.empty())
    inputs.initialStrokes = parseStrokes(automaticStrokesJson, "automatic strokes");
  return inputs;
}

namespace {

// The sketch strokes a baker message is about: it quotes stroke names ('left-ear', 'back/1').
std::vector<std::size_t> strokesNamedIn(const std::string& message, const Sketch& sketch) {
  std::vector<std::size_t> named;
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i)
    if (const std::string& name = sketch.strokes[i].name;  // a piece of a split stroke: 'back/1'
        !name.empty() && (message.find("'" + name + "'") != std::string::npos ||
                          message.find("'" + name + "/") != std::string::npos))
      named.push_back(i);
  return named;
}

void colourPatches(SegmentationView& view, const Segmentation& segmentation) {
  const std::vector<uint32_t> match = matchingPolycubePatches(segmentation);
  std::vector<uint32_t> colourOfPolycubePatch(segmentation.polycubePatches.size(), kUnmatched);
  for (uint32_t m = 0; m < match.size(); ++m)
    if (match[m] != kUnmatched) {
      colourOfPolycubePatch[match[m]] = m;
      ++view.matchedPatches;
    }
  view.meshColor.resize(segmentation.meshTrianglePatch.size(), kUnmatched);
  for (std::size_t t = 0; t < view.meshColor.size(); ++t) {
    const uint32_t p = segmentation.meshTrianglePatch[t];
    if (p < match.size() && match[p] != kUnmatched) view.meshColor[t] = p;
  }
  view.polycubeColor.resize(segmentation.polycubeTrianglePatch.size(), kUnmatched);
  for (std::size_t t = 0; t < view.polycubeColor.size(); ++t) {
    const uint32_t p = segmentation.polycubeTrianglePatch[t];
    if (p < colourOfPolycubePatch.size()) view.polycubeColor[t] = colourOfPolycubePatch[p];
  }
  view.meshPatches = segmentation.meshPatches.size();
  view.polycubePatches = segmentation.polycubePatches.size();
}

}  // namespace

std::optional<SegmentationView> segmentSketch(const EditorInputs& inputs, const Sketch& sketch, uint64_t revision,
                                              const std::function<bool()>& superseded) {
  const auto start = std::chrono::steady_clock::now();
  SegmentationView view;
  view.revision = revision;
  const auto finish = [&]() -> std::optional<SegmentationView> {
    view.strokesNamed = strokesNamedIn(view.message, sketch);
    view.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(view);
  };
  const auto allGrey = [&] {
    view.mesh = inputs.mesh.loaded.mesh;
    view.polycube = inputs.polycubeTriangles;
    view.meshColor.assign(view.mesh.triangles.size(), kUnmatched);
    view.polycubeColor.assign(view.polycube.triangles.size(), kUnmatched);
  };
  std::optional<StrokeStage> strokes;
  std::vector<std::size_t> strokeOfFileStroke;
  try {
    strokes = loadSketchedStrokeStage(inputs.settings, sketch.strokeFile(&strokeOfFileStroke), "strokes.json",
                                      inputs.mesh.loaded.mesh, inputs.polycubeTriangles, inputs.genus);
  } catch (const InputError& error) {
    view.message = error.what();
    allGrey();
    return finish();
  }
  for (const StrokeSpec& stroke : strokes->file.strokes)
    if (stroke.generated) view.tunnels.push_back({stroke.meshPoints, stroke.polycubePoints});
  const SnappedStrokes& snapped = strokes->snapped();
  for (std::size_t j = 0; j < snapped.meshStrokes.size(); ++j)
    if (snapped.meshStrokes[j].sourceStroke < strokeOfFileStroke.size())
      view.strokePieces.push_back({strokeOfFileStroke[snapped.meshStrokes[j].sourceStroke], snapped.meshStrokes[j].closed,
                                   {snapped.meshStrokes[j].points, snapped.polycubeStrokes[j].points}});
  if (superseded && superseded()) return std::nullopt;
  try {
    const Segmentation segmentation = segmentForMap(strokes->snapped(), inputs.polycube.mapSurface, inputs.mapOptions);
    if (superseded && superseded()) return std::nullopt;
    view.mesh = strokes->snapped().mesh;
    view.polycube = strokes->snapped().polycube;
    colourPatches(view, segmentation);
    view.consistent = segmentation.inconsistency.empty();
    if (!view.consistent) view.message = "strokes.json: " + segmentation.inconsistency;
  } catch (const InputError& error) {
    view.message = error.what();
    allGrey();
  }
  return finish();
}

runtime::PaneSurface paneSurface(const TriangleMesh& mesh, const std::vector<uint32_t>& colours, const glm::vec3& center,
                                 float radius) {
  runtime::PaneSurface surface;
  surface.positions.reserve(mesh.positions.size());
  for (const glm::dvec3& p : mesh.positions) surface.positions.emplace_back(p);
  surface.triangles = mesh.triangles;
  surface.trianglePatch = colours;
  surface.center = center;
  surface.radius = radius;
  return surface;
}

SegmentationWorker::SegmentationWorker(const EditorInputs& inputs, std::pair<glm::vec3, float> meshFraming,
                                       std::pair<glm::vec3, float> polycubeFraming)
    : inputs_(inputs), meshFraming_(meshFraming), polycubeFraming_(polycubeFraming), thread_([this] { run(); }) {}

SegmentationWorker::~SegmentationWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  newest_ = UINT64_MAX;  // abandons the running one at its next stage
  wake_.notify_all();
  thread_.join();
}

void SegmentationWorker::request(const Sketch& sketch, uint64_t revision) {
  {
    std::lock_guard lock(mutex_);
    pending_.emplace(sketch, revision);
    newest_ = revision;
  }
  wake_.notify_all();
}

std::optional<SegmentationView> SegmentationWorker::take() {
  std::lock_guard lock(mutex_);
  std::optional<SegmentationView> result = std::move(done_);
  done_.reset();
  if (result && result->revision != newest_) return std::nullopt;
  return result;
}

bool SegmentationWorker::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || pending_.has_value();
}

void SegmentationWorker::run() {
  for (;;) {
    std::pair<Sketch, uint64_t> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      job = std::move(*pending_);
      pending_.reset();
      running_ = true;
    }
    const uint64_t revision = job.second;
    std::optional<SegmentationView> view =
        segmentSketch(inputs_, job.first, revision, [&] { return newest_.load() != revision; });
    if (view && newest_.load() == revision) {
      view->meshSurface.emplace(paneSurface(view->mesh, view->meshColor, meshFraming_.first, meshFraming_.second));
      view->polycubeSurface.emplace(
          paneSurface(view->polycube, view->polycubeColor, polycubeFraming_.first, polycubeFraming_.second));
    }
    std::lock_guard lock(mutex_);
    running_ = false;
    if (view && view->revision == newest_) done_ = std::move(view);
  }
}

}  // namespace cubist::editor
