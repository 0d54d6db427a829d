// Stamps, drags and snapshots over the paint texels (paint_canvas.h).
#include "cubist/paint/paint_canvas.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "cubist/engine/error.h"
#include "cubist/engine/paint_sampling.h"

namespace cubist::paint {
namespace {

namespace ps = paint_sampling;

void checkRange(const char* name, float value, float low, float high) {
  if (!(value >= low && value <= high))
    throw InputError(std::string("brush ") + name + " is " + std::to_string(value) + "; give one in [" +
                     std::to_string(low) + ", " + std::to_string(high) + "]");
}

// The brush's strength at a distance of `x` radii from its centre.
float falloff(float x, float hardness) {
  if (x <= hardness) return 1.0f;
  const float t = (x - hardness) / (1.0f - hardness);
  return 1.0f - t * t * (3.0f - 2.0f * t);
}

uint32_t quantise(float value) { return uint32_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f)); }

// `colour` at strength `s` over the texel's straight-alpha colour.
uint32_t over(uint32_t old, const glm::vec3& colour, float s) {
  const glm::vec4 o = ps::cubistUnpackPaint(old);
  const float alpha = s + o.a * (1.0f - s);
  // Too faint to store: an unpainted texel stays 0, colour included (exporters and readers
  // that premultiply would otherwise see colour under alpha 0).
  if (quantise(alpha) == 0) return old;
  const glm::vec3 c = alpha > 0.0f ? (colour * s + glm::vec3(o) * o.a * (1.0f - s)) / alpha : glm::vec3(0.0f);
  return quantise(c.r) | (quantise(c.g) << 8) | (quantise(c.b) << 16) | (quantise(alpha) << 24);
}

float boxDistance(const glm::vec3& p, const glm::vec3& low, const glm::vec3& high) {
  return glm::length(glm::max(glm::max(low - p, p - high), glm::vec3(0.0f)));
}

}  // namespace

void checkBrush(const BrushSettings& brush) {
  checkRange("radius", brush.radius, 1e-5f, 1.0f);
  for (int k = 0; k < 3; ++k) checkRange("colour", brush.color[k], 0.0f, 1.0f);
  checkRange("hardness", brush.hardness, 0.0f, 1.0f);
  checkRange("opacity", brush.opacity, 0.0f, 1.0f);
  checkRange("spacing", brush.spacing, 0.01f, 4.0f);
}

PaintCanvas::PaintCanvas(const Asset& asset, uint32_t resolution)
    : resolution_(asset.paint ? asset.paint->resolution : resolution) {
  if (resolution_ < ps::kCubistPaintMinResolution || resolution_ > ps::kCubistPaintMaxResolution ||
      !std::has_single_bit(resolution_))
    throw InputError("paint resolution " + std::to_string(resolution_) + " is not a power of two in " +
                     std::to_string(ps::kCubistPaintMinResolution) + ".." + std::to_string(ps::kCubistPaintMaxResolution));
  const uint32_t faces = uint32_t(asset.base.quads.size()), per = (resolution_ + 1) * (resolution_ + 1);
  faces_.resize(faces);
  if (asset.paint)
    for (uint32_t f = 0; f < faces; ++f)
      if (const uint32_t at = asset.paint->faceOffset[f]; at != ps::kCubistNoPaint)
        faces_[f] = std::make_shared<const std::vector<uint32_t>>(asset.paint->texels.begin() + at,
                                                                  asset.paint->texels.begin() + at + per);
  owners_ = paintTexelOwners(asset.base, resolution_);
  aliasStart_.assign(owners_.size() + 1, 0);
  for (uint32_t t = 0; t < owners_.size(); ++t)
    if (owners_[t] != t) ++aliasStart_[owners_[t] + 1];
  for (std::size_t t = 0; t < owners_.size(); ++t) aliasStart_[t + 1] += aliasStart_[t];
  aliases_.resize(aliasStart_.back());
  weighedBy_.assign(owners_.size(), 0u);
  std::vector<uint32_t> fill(aliasStart_.begin(), aliasStart_.end() - 1);
  for (uint32_t t = 0; t < owners_.size(); ++t)
    if (owners_[t] != t) aliases_[fill[owners_[t]]++] = t;
}

uint32_t& PaintCanvas::writable(uint32_t face, uint32_t texel) {
  std::shared_ptr<const std::vector<uint32_t>>& block = faces_[face];
  if (!block) {
    block = std::make_shared<const std::vector<uint32_t>>((resolution_ + 1) * (resolution_ + 1), 0u);
  } else if (block.use_count() > 1) {  // a snapshot holds it: copy before writing
    block = std::make_shared<const std::vector<uint32_t>>(*block);
  }
  // The block was made non-const here and no snapshot shares it any more.
  return const_cast<std::vector<uint32_t>&>(*block)[texel];
}

uint32_t PaintCanvas::word(uint32_t face, uint32_t i, uint32_t j) const {
  const auto& block = faces_[face];
  return block ? (*block)[ps::cubistPaintTexelIndex(resolution_, i, j)] : 0u;
}

StampResult PaintCanvas::stamp(const PaintSurface& surface, const glm::vec3& centre, const BrushSettings& brush,
                               const std::vector<bool>& hidden) {
  checkBrush(brush);
  CUBIST_ASSERT(surface.resolution() == resolution_ && surface.faceCount() == faces_.size(),
                "the surface is evaluated at the canvas's texels");
  const float radius = brush.radius * surface.diagonal();
  const uint32_t per = (resolution_ + 1) * (resolution_ + 1), row = resolution_ + 1;
  StampResult result;
  if (++stamps_ == 0) {  // wrapped: forget every mark
    std::fill(weighedBy_.begin(), weighedBy_.end(), 0u);
    stamps_ = 1;
  }
  for (uint32_t f = 0; f < faces_.size(); ++f) {
    if ((!hidden.empty() && hidden[f]) || boxDistance(centre, surface.boxLow(f), surface.boxHigh(f)) >= radius) continue;
    bool touched = false;
    for (uint32_t t = 0; t < per; ++t) {
      const uint32_t owner = owners_[f * per + t];
      if (weighedBy_[owner] == stamps_) continue;
      const uint32_t of = owner / per, oi = owner % per % row, oj = owner % per / row;
      const float d = glm::length(surface.texelPoint(of, oi, oj) - centre);
      if (d >= radius) continue;
      weighedBy_[owner] = stamps_;
      const uint32_t old = word(of, oi, oj);
      const uint32_t value = over(old, brush.color, brush.opacity * falloff(d / radius, brush.hardness));
      if (value == old) continue;
      writable(of, owner % per) = value;
      for (uint32_t a = aliasStart_[owner]; a < aliasStart_[owner + 1]; ++a)
        writable(aliases_[a] / per, aliases_[a] % per) = value;
      ++result.texels;
      touched = true;
    }
    result.faces += touched;
  }
  return result;
}

StampResult PaintCanvas::drag(const PaintSurface& surface, const glm::vec3& from, const glm::vec3& to,
                              const BrushSettings& brush, const std::vector<bool>& hidden) {
  checkBrush(brush);
  const float step = brush.spacing * brush.radius * surface.diagonal();
  const int stamps = std::max(1, int(std::ceil(glm::length(to - from) / step)));
  StampResult total;
  for (int k = 1; k <= stamps; ++k) {
    const glm::vec3 chord = from + (to - from) * (float(k) / float(stamps));
    const StampResult r = stamp(surface, k == stamps ? to : surface.nearestTexelPoint(chord, hidden), brush, hidden);
    total.texels += r.texels;
    total.faces += r.faces;
  }
  return total;
}

void PaintCanvas::restore(const PaintSnapshot& snapshot) {
  CUBIST_ASSERT(snapshot.faces.size() == faces_.size(), "a snapshot of this canvas");
  faces_ = snapshot.faces;
}

AssetPaint PaintCanvas::toAssetPaint() const {
  AssetPaint paint;
  paint.resolution = resolution_;
  for (const auto& block : faces_) {
    const bool stored = block && std::any_of(block->begin(), block->end(), [](uint32_t w) { return w != 0; });
    paint.faceOffset.push_back(stored ? uint32_t(paint.texels.size()) : ps::kCubistNoPaint);
    if (stored) paint.texels.insert(paint.texels.end(), block->begin(), block->end());
  }
  return paint;
}

}  // namespace cubist::paint
