#pragma once
// The editor's Paint mode (docs/editor.md): the baked asset painted with the painting library's
// brush (cubist_paint), on M in the left pane and on the surface the slider picks (M, P or a
// morph between them) in the right one. This holds the painting document: the asset, its
// canvas, the hidden polycube cells and the undo steps (canvas snapshots); the window only
// draws what it hands out and passes it the pointer's rays.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "cubist/editor/view_layout.h"
#include "cubist/engine/asset.h"
#include "cubist/paint/paint_canvas.h"
#include "cubist/paint/paint_surface.h"

namespace cubist::editor {

// The ray from window pixel (x, y) through the pane's camera, as pickSurface casts it (origin on
// the near plane, direction to the far plane).
paint::Ray paneRay(double x, double y, const runtime::PaneCamera& camera, const PaneRect& pane, const Framing& framing);
// The sphere around a paint surface's texel points (what a paint pane frames).
Framing framingOf(const paint::PaintSurface& surface);
// The surface the slider's weight w picks: 0 is M, 1 is P, between them the morph.
paint::SurfaceChoice surfaceForWeight(float weight);

// What Save + export writes into the output folder.
struct PaintOutputs {
  std::filesystem::path asset, png, exr, obj, gltf;
};
PaintOutputs paintOutputs(const std::filesystem::path& dir);

class PaintSession {
public:
  // `asset` must have P's points (chunk PCUB: every bake writes it; older assets get it with
  // paint::attachPolycube). Throws InputError naming `name` otherwise.
  PaintSession(Asset asset, const std::string& name);
  // The surfaces refer to the session's own asset: it stays where it was made.
  PaintSession(const PaintSession&) = delete;
  PaintSession& operator=(const PaintSession&) = delete;

  const Asset& asset() const { return asset_; }
  const paint::PaintCanvas& canvas() const { return canvas_; }
  // Pane 0 paints on M, pane 1 on the slider's surface.
  const paint::PaintSurface& surface(std::size_t pane) const { return pane == 0 ? model_ : *chosen_; }
  float weight() const { return weight_; }
  void setWeight(float weight);  // re-evaluates pane 1's surface (a geometry change)

  std::optional<paint::SurfaceHit> pick(std::size_t pane, const paint::Ray& ray) const;
  // A drag: its first point stamps (and is one undo step), the next ones drag the brush on.
  void beginStroke(std::size_t pane, const glm::vec3& point);
  void continueStroke(std::size_t pane, const glm::vec3& point);
  bool undo();
  bool redo();
  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }

  // Hides the polycube cell of the face the ray hits first, so that what it covers can be
  // reached (rays pass through its faces, stamps leave them alone). Returns the cell, if any.
  std::optional<glm::ivec3> hideCellAt(std::size_t pane, const paint::Ray& ray);
  void showAllCells();
  std::size_t hiddenCellCount() const { return hiddenCells_.size(); }

  // The pane's surface as the window draws it: every face that is not hidden as a grid of at
  // most 16 x 16 cells on its texel points, two triangles a cell; and each triangle's colour
  // (its cell's texels' mean paint over grey, sRGB RGBA8), in the same order.
  runtime::PaneSurface displaySurface(std::size_t pane) const;
  std::vector<uint32_t> displayColors(std::size_t pane) const;
  // Bumped by every change of what is painted / of what is drawn where.
  uint64_t paintRevision() const { return paintRevision_; }
  uint64_t geometryRevision() const { return geometryRevision_; }

  // Writes the painted asset (chunk PANT) and exports the atlas (PNG, EXR) with the UV'd OBJ and
  // glTF of the dense surface, into `dir` (paintOutputs).
  PaintOutputs save(const std::filesystem::path& dir);

  paint::BrushSettings brush;

private:
  Asset asset_;
  paint::PaintCanvas canvas_;
  paint::PaintSurface model_;
  std::optional<paint::PaintSurface> chosen_;
  float weight_ = 1.0f;
  std::set<std::tuple<int, int, int>> hiddenCells_;
  std::vector<bool> hidden_;
  std::vector<paint::PaintSnapshot> undo_, redo_;
  glm::vec3 last_{0.0f};
  uint64_t paintRevision_ = 0, geometryRevision_ = 0;
};

}  // namespace cubist::editor
