#pragma once
// The editor's document: stroke pairs sketched on M and P, the two control points, and the
// undo history. A stroke drawn on one side waits for its counterpart on the other; only paired
// strokes reach the segmentation and strokes.json (docs/strokes-format.md), whose reader
// refuses a stroke with points on one side only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/baker/strokes/strokes.h"

namespace cubist::editor {

enum class Side { Mesh = 0, Polycube = 1 };
inline const char* sideName(Side side) { return side == Side::Mesh ? "mesh" : "polycube"; }
inline std::size_t sideIndex(Side side) { return side == Side::Mesh ? 0 : 1; }

struct SketchStroke {
  std::string name;
  bool closed = false;
  std::array<std::vector<glm::dvec3>, 2> points;  // by sideIndex
  bool paired() const { return !points[0].empty() && !points[1].empty(); }
  // Paired, with enough points on each side for the baker (2, or 3 when closed): a stroke drawn
  // in pieces is incomplete until its last piece.
  bool complete() const {
    const std::size_t needed = closed ? 3 : 2;
    return points[0].size() >= needed && points[1].size() >= needed;
  }
};

struct Sketch {
  std::vector<SketchStroke> strokes;
  // [k][side]: control point k on M and on P (genus > 0 needs both pairs).
  std::array<std::array<std::optional<glm::dvec3>, 2>, 2> controlPoints;

  bool controlPointsComplete() const;
  // What the baker reads: the complete strokes (in order) and the control points when all four
  // are placed. `strokeOfFileStroke`, when given, receives each file stroke's index here.
  StrokeFile strokeFile(std::vector<std::size_t>* strokeOfFileStroke = nullptr) const;
  static Sketch fromStrokeFile(const StrokeFile& file);
};

// Edits as whole-document snapshots (a sketch is a few kilobytes): every change is undoable,
// and `revision` grows with each change, undo and redo, so a result computed for an older
// revision is recognisably stale.
class SketchHistory {
public:
  explicit SketchHistory(Sketch initial = {}) : current_(std::move(initial)) {}

  const Sketch& sketch() const { return current_; }
  uint64_t revision() const { return revision_; }
  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  void undo();
  void redo();

  // Points drawn on `side`. They complete the first stroke still missing that side (it keeps
  // its name and `closed`), or start a new stroke named "stroke N" that waits for its
  // counterpart. Returns the stroke's index; no points change nothing (nullopt).
  std::optional<std::size_t> addPoints(Side side, std::vector<glm::dvec3> points, bool closed);
  void deleteStroke(std::size_t index);
  // Replaces one side's points of a stroke (a move, already snapped to the surface).
  void setStrokePoints(std::size_t index, Side side, std::vector<glm::dvec3> points);
  void setControlPoint(std::size_t k, Side side, const glm::dvec3& point);
  void setClosed(std::size_t index, bool closed);

private:
  void commit(Sketch next);
  Sketch current_;
  std::vector<Sketch> undo_, redo_;
  uint64_t revision_ = 0;
};

}  // namespace cubist::editor
