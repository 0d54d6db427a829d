#include "cubist/editor/sketch.h"

#include "cubist/engine/error.h"

namespace cubist::editor {

bool Sketch::controlPointsComplete() const {
  for (const auto& pair : controlPoints)
    for (const auto& point : pair)
      if (!point) return false;
  return true;
}

StrokeFile Sketch::strokeFile(std::vector<std::size_t>* strokeOfFileStroke) const {
  StrokeFile file;
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const SketchStroke& s = strokes[i];
    if (!s.complete()) continue;
    StrokeSpec spec;
    spec.name = s.name;
    spec.closed = s.closed;
    spec.meshPoints = s.points[0];
    spec.polycubePoints = s.points[1];
    file.strokes.push_back(std::move(spec));
    if (strokeOfFileStroke) strokeOfFileStroke->push_back(i);
  }
  if (controlPointsComplete())
    for (const auto& pair : controlPoints) file.controlPoints.push_back({*pair[0], *pair[1]});
  return file;
}

Sketch Sketch::fromStrokeFile(const StrokeFile& file) {
  Sketch sketch;
  for (const StrokeSpec& spec : file.strokes) {
    if (spec.generated) continue;
    sketch.strokes.push_back({spec.name, spec.closed, {spec.meshPoints, spec.polycubePoints}});
  }
  for (std::size_t k = 0; k < file.controlPoints.size() && k < 2; ++k)
    sketch.controlPoints[k] = {file.controlPoints[k].mesh, file.controlPoints[k].polycube};
  return sketch;
}

void SketchHistory::commit(Sketch next) {
  undo_.push_back(std::move(current_));
  current_ = std::move(next);
  redo_.clear();
  ++revision_;
}

void SketchHistory::undo() {
  if (undo_.empty()) return;
  redo_.push_back(std::move(current_));
  current_ = std::move(undo_.back());
  undo_.pop_back();
  ++revision_;
}

void SketchHistory::redo() {
  if (redo_.empty()) return;
  undo_.push_back(std::move(current_));
  current_ = std::move(redo_.back());
  redo_.pop_back();
  ++revision_;
}

std::optional<std::size_t> SketchHistory::addPoints(Side side, std::vector<glm::dvec3> points, bool closed) {
  const std::size_t s = sideIndex(side);
  Sketch next = current_;
  std::optional<std::size_t> waiting;
  for (std::size_t i = 0; i < next.strokes.size() && !waiting; ++i)
    if (next.strokes[i].points[s].empty()) waiting = i;
  if (points.empty()) return std::nullopt;
  std::size_t index = 0;
  if (waiting) {
    index = *waiting;
  } else {
    // A name no stroke has yet: the baker's messages name strokes, and the editor finds the
    // stroke a message is about by its name.
    std::size_t n = next.strokes.size() + 1;
    const auto taken = [&](const std::string& name) {
      for (const SketchStroke& stroke : next.strokes)
        if (stroke.name == name) return true;
      return false;
    };
    while (taken("stroke " + std::to_string(n))) ++n;
    next.strokes.push_back({"stroke " + std::to_string(n), closed, {}});
    index = next.strokes.size() - 1;
  }
  next.strokes[index].points[s] = std::move(points);
  commit(std::move(next));
  return index;
}

void SketchHistory::deleteStroke(std::size_t index) {
  CUBIST_ASSERT(index < current_.strokes.size(), "deleting a stroke that does not exist");
  Sketch next = current_;
  next.strokes.erase(next.strokes.begin() + std::ptrdiff_t(index));
  commit(std::move(next));
}

void SketchHistory::setStrokePoints(std::size_t index, Side side, std::vector<glm::dvec3> points) {
  CUBIST_ASSERT(index < current_.strokes.size(), "moving a stroke that does not exist");
  Sketch next = current_;
  next.strokes[index].points[sideIndex(side)] = std::move(points);
  commit(std::move(next));
}

void SketchHistory::setControlPoint(std::size_t k, Side side, const glm::dvec3& point) {
  CUBIST_ASSERT(k < 2, "there are two control points");
  Sketch next = current_;
  next.controlPoints[k][sideIndex(side)] = point;
  commit(std::move(next));
}

void SketchHistory::setClosed(std::size_t index, bool closed) {
  CUBIST_ASSERT(index < current_.strokes.size(), "closing a stroke that does not exist");
  Sketch next = current_;
  next.strokes[index].closed = closed;
  commit(std::move(next));
}

}  // namespace cubist::editor
