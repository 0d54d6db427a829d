// The editor's Paint mode: the painting library's canvas, surfaces, picking and export behind
// the window's panes (docs/design/editor.md). Nothing here paints or picks by itself.
#include "cubist/editor/paint_mode.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "cubist/engine/error.h"
#include "cubist/engine/paint_sampling.h"
#include "cubist/paint/paint_export.h"

namespace cubist::editor {
namespace {

// Display cells a face side: 16 x 16 x 2 triangles a face keeps a content model's panes near a
// hundred thousand triangles each (bunny-small: 200 faces), which lavapipe draws in a frame.
constexpr uint32_t kDisplayCells = 16;

uint32_t displayStep(uint32_t resolution) { return std::max(1u, resolution / kDisplayCells); }

// A display cell's colour: the mean of its texels' paint, premultiplied, over the panes' grey
// (base.frag's albedo, in sRGB), packed as the base pass's CUBIST_COLOR_PACKED reads it.
uint32_t cellColor(const paint::PaintCanvas& canvas, uint32_t face, uint32_t i0, uint32_t j0, uint32_t step) {
  const glm::vec3 grey(0.906f, 0.898f, 0.882f);
  glm::vec4 sum(0.0f);
  for (uint32_t j = j0; j <= j0 + step; ++j)
    for (uint32_t i = i0; i <= i0 + step; ++i) sum += paint_sampling::cubistPremultipliedPaint(canvas.word(face, i, j));
  sum /= float((step + 1) * (step + 1));
  const glm::vec3 c = glm::vec3(sum) + (1.0f - sum.a) * grey;
  const auto byte = [](float v) { return uint32_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return byte(c.r) | byte(c.g) << 8 | byte(c.b) << 16 | 255u << 24;
}

}  // namespace

paint::Ray paneRay(double x, double y, const runtime::PaneCamera& camera, const PaneRect& pane, const Framing& framing) {
  const WindowRay ray = windowRay(x, y, camera, pane, framing);
  return {glm::vec3(ray.origin), glm::vec3(ray.direction)};
}

Framing framingOf(const paint::PaintSurface& surface) {
  glm::vec3 low(std::numeric_limits<float>::max()), high(-std::numeric_limits<float>::max());
  for (uint32_t f = 0; f < surface.faceCount(); ++f) {
    low = glm::min(low, surface.boxLow(f));
    high = glm::max(high, surface.boxHigh(f));
  }
  return {0.5f * (low + high), std::max(0.5f * glm::length(high - low), 1e-6f)};
}

paint::SurfaceChoice surfaceForWeight(float weight) {
  if (weight <= 0.0f) return {paint::SurfaceKind::Model, 0.0f};
  if (weight >= 1.0f) return {paint::SurfaceKind::Polycube, 1.0f};
  return {paint::SurfaceKind::Morph, weight};
}

PaintOutputs paintOutputs(const std::filesystem::path& dir) {
  return {dir / "painted.cubist", dir / "paint.png", dir / "paint.exr", dir / "painted.obj", dir / "painted.gltf"};
}

PaintSession::PaintSession(Asset asset, const std::string& name)
    : asset_(std::move(asset)),
      canvas_(asset_),
      model_(asset_, surfaceForWeight(0.0f), canvas_.resolution()),
      hidden_(asset_.base.quads.size(), false) {
  if (!asset_.polycube)
    throw InputError(name + ": has no polycube points (chunk PCUB), which painting on P needs; give the polycube it "
                            "was baked from with --polycube");
  chosen_.emplace(asset_, surfaceForWeight(weight_), canvas_.resolution());
}

void PaintSession::setWeight(float weight) {
  weight = std::clamp(weight, 0.0f, 1.0f);
  if (weight == weight_) return;
  weight_ = weight;
  chosen_.reset();
  chosen_.emplace(asset_, surfaceForWeight(weight_), canvas_.resolution());
  ++geometryRevision_;
}

std::optional<paint::SurfaceHit> PaintSession::pick(std::size_t pane, const paint::Ray& ray) const {
  return surface(pane).intersect(ray, hidden_);
}

void PaintSession::beginStroke(std::size_t pane, const glm::vec3& point) {
  undo_.push_back(canvas_.snapshot());
  redo_.clear();
  canvas_.stamp(surface(pane), point, brush, hidden_);
  last_ = point;
  ++paintRevision_;
}

void PaintSession::continueStroke(std::size_t pane, const glm::vec3& point) {
  if (canvas_.drag(surface(pane), last_, point, brush, hidden_).texels > 0) ++paintRevision_;
  last_ = point;
}

bool PaintSession::undo() {
  if (undo_.empty()) return false;
  redo_.push_back(canvas_.snapshot());
  canvas_.restore(undo_.back());
  undo_.pop_back();
  ++paintRevision_;
  return true;
}

bool PaintSession::redo() {
  if (redo_.empty()) return false;
  undo_.push_back(canvas_.snapshot());
  canvas_.restore(redo_.back());
  redo_.pop_back();
  ++paintRevision_;
  return true;
}

std::optional<glm::ivec3> PaintSession::hideCellAt(std::size_t pane, const paint::Ray& ray) {
  const std::optional<paint::SurfaceHit> hit = pick(pane, ray);
  if (!hit) return std::nullopt;
  const glm::ivec3 cell = asset_.polycube->squareCell[asset_.base.quadSquare[hit->face]];
  hiddenCells_.insert({cell.x, cell.y, cell.z});
  std::vector<glm::ivec3> cells;
  for (const auto& [i, j, k] : hiddenCells_) cells.emplace_back(i, j, k);
  hidden_ = paint::hiddenFaces(asset_, cells);
  ++geometryRevision_;
  return cell;
}

void PaintSession::showAllCells() {
  if (hiddenCells_.empty()) return;
  hiddenCells_.clear();
  hidden_.assign(asset_.base.quads.size(), false);
  ++geometryRevision_;
}

runtime::PaneSurface PaintSession::displaySurface(std::size_t pane) const {
  const paint::PaintSurface& s = surface(pane);
  const uint32_t step = displayStep(s.resolution()), cells = s.resolution() / step, side = cells + 1;
  runtime::PaneSurface out;
  for (uint32_t f = 0; f < s.faceCount(); ++f) {
    if (hidden_[f]) continue;
    const auto base = uint32_t(out.positions.size());
    for (uint32_t j = 0; j <= cells; ++j)
      for (uint32_t i = 0; i <= cells; ++i) out.positions.push_back(s.texelPoint(f, i * step, j * step));
    for (uint32_t j = 0; j < cells; ++j)
      for (uint32_t i = 0; i < cells; ++i) {
        const uint32_t a = base + j * side + i;
        out.triangles.push_back({a, a + 1, a + side + 1});
        out.triangles.push_back({a, a + side + 1, a + side});
      }
  }
  const Framing framing = framingOf(s);
  out.center = framing.center;
  out.radius = framing.radius;
  out.trianglePatch = displayColors(pane);
  return out;
}

std::vector<uint32_t> PaintSession::displayColors(std::size_t pane) const {
  const uint32_t step = displayStep(canvas_.resolution()), cells = canvas_.resolution() / step;
  std::vector<uint32_t> colors;
  colors.reserve(std::size_t(2) * cells * cells * surface(pane).faceCount());
  for (uint32_t f = 0; f < surface(pane).faceCount(); ++f) {
    if (hidden_[f]) continue;
    for (uint32_t j = 0; j < cells; ++j)
      for (uint32_t i = 0; i < cells; ++i) {
        const uint32_t color = cellColor(canvas_, f, i * step, j * step, step);
        colors.insert(colors.end(), {color, color});
      }
  }
  return colors;
}

PaintOutputs PaintSession::save(const std::filesystem::path& dir) {
  const PaintOutputs out = paintOutputs(dir);
  std::filesystem::create_directories(dir);
  asset_.paint = canvas_.toAssetPaint();
  writeAsset(out.asset, asset_);
  const paint::PaintAtlas atlas = paint::makePaintAtlas(*asset_.paint, uint32_t(asset_.base.quads.size()));
  paint::writePaintAtlas(out.png, atlas);
  paint::writePaintAtlas(out.exr, atlas);
  paint::writePaintedMesh(out.obj, asset_, atlas, out.png);
  paint::writePaintedMesh(out.gltf, asset_, atlas, out.png);
  return out;
}

}  // namespace cubist::editor
