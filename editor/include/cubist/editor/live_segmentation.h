#pragma once
// The editor's inputs (M, P, and the settings the bake would use), loaded by the baker itself,
// and the segmentation of a sketch by the baker's own stroke snapping and segmentation, run off
// the UI thread: the editor shows what the bake would make of the strokes, never its own guess.
#include <array>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cubist/baker/pipeline/bake.h"
#include "cubist/editor/sketch.h"
#include "cubist/runtime/app_window.h"

namespace cubist::editor {

// A colour id per triangle: matched patch pairs share one; the rest are kUnmatched (grey).
inline constexpr uint32_t kUnmatched = 0xffffffffu;

struct EditorInputs {
  BakeSettings settings;  // the mesh, the polycube (none: the automatic one), snap tolerance, levels
  MeshStage mesh;
  PolycubeStage polycube;
  TriangleMesh polycubeTriangles;  // P's base surface triangulated, as the strokes snap onto it
  int genus = 0;
  PolycubeMapOptions mapOptions;   // as the bake's map stage takes them
  // What the editor starts from: the --strokes file, else the automatic strokes of an automatic
  // polycube, else none.
  StrokeFile initialStrokes;
};

// Loads M and P as `cubist-bake --check-inputs` does (the automatic polycube where
// settings.polycubePath is empty) and reads `strokesPath` without snapping it, so that a
// sketch with a bad stroke can still be opened and fixed. Throws InputError as the bake would.
EditorInputs loadEditorInputs(const BakeSettings& settings, const std::optional<std::filesystem::path>& strokesPath);

struct SegmentationView {
  uint64_t revision = 0;
  TriangleMesh mesh, polycube;  // M and the refined P with the strokes inserted (where snapping worked)
  std::vector<uint32_t> meshColor, polycubeColor;  // per triangle of `mesh` and `polycube`
  std::size_t meshPatches = 0, polycubePatches = 0, matchedPatches = 0;
  bool consistent = false;
  // Why not: the baker's InputError (a stroke that cannot be drawn) or the segmentation's
  // inconsistency, as the bake would print it.
  std::string message;
  std::vector<std::size_t> strokesNamed;  // sketch strokes the message names, by index
  // The strokes as the baker drew them (its shortest paths between the snapped points), in
  // pieces where crossings split them: which sketch stroke, and the path on M and on P.
  struct StrokePiece {
    std::size_t stroke = 0;
    bool closed = false;
    std::array<std::vector<glm::dvec3>, 2> points;
  };
  std::vector<StrokePiece> strokePieces;
  // The tunnel loops the baker added for genus > 0 (between the control points): points on M and on P.
  std::vector<std::array<std::vector<glm::dvec3>, 2>> tunnels;
  double seconds = 0.0;
  // `mesh` and `polycube` in their colours as the panes draw them, made beside the segmentation
  // so that the window's thread only uploads them (made by the worker; segmentSketch leaves them).
  std::optional<runtime::PreparedSurface> meshSurface, polycubeSurface;
};

// A surface in its patch colours, as a pane draws it; `framing` bounds its depth.
runtime::PaneSurface paneSurface(const TriangleMesh& mesh, const std::vector<uint32_t>& colours, const glm::vec3& center,
                                 float radius);

// Snaps the sketch's paired strokes and segments M and P as the bake's map stage would.
// `superseded`, polled between the stages, abandons the work (nullopt) once it returns true.
std::optional<SegmentationView> segmentSketch(const EditorInputs& inputs, const Sketch& sketch, uint64_t revision,
                                              const std::function<bool()>& superseded = {});

// One background thread segmenting the newest sketch it was given: a request replaces any
// waiting one, and the running one is abandoned at its next stage boundary when a newer one
// arrives (its result is never shown).
class SegmentationWorker {
public:
  // The framings (centre, radius) are the panes' for M and P, for the surfaces it prepares.
  SegmentationWorker(const EditorInputs& inputs, std::pair<glm::vec3, float> meshFraming,
                     std::pair<glm::vec3, float> polycubeFraming);
  ~SegmentationWorker();
  SegmentationWorker(const SegmentationWorker&) = delete;
  SegmentationWorker& operator=(const SegmentationWorker&) = delete;

  void request(const Sketch& sketch, uint64_t revision);
  // The newest finished result not yet taken, if it is for the newest request.
  std::optional<SegmentationView> take();
  // A request is waiting or running.
  bool busy() const;

private:
  void run();
  const EditorInputs& inputs_;
  std::pair<glm::vec3, float> meshFraming_, polycubeFraming_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<std::pair<Sketch, uint64_t>> pending_;
  std::optional<SegmentationView> done_;
  std::atomic<uint64_t> newest_{0};
  bool running_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace cubist::editor
