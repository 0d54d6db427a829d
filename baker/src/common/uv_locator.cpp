#include "cubist/baker/common/uv_locator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>

namespace cubist::detail {

UvLocator::UvLocator(const std::vector<glm::dvec2>& uv, const std::vector<std::array<uint32_t, 3>>& triangles)
    : uv_(uv), triangles_(triangles) {
  min_ = glm::dvec2(std::numeric_limits<double>::max());
  max_ = glm::dvec2(std::numeric_limits<double>::lowest());
  for (const auto& t : triangles)
    for (uint32_t v : t) {
      min_ = glm::min(min_, uv[v]);
      max_ = glm::max(max_, uv[v]);
    }
  cells_ = std::max(1, int(std::sqrt(double(triangles.size()) / 2.0)));
  cellSize_ = std::max(max_.x - min_.x, max_.y - min_.y) / cells_ * (1.0 + 1e-9) + 1e-300;

  // Two passes over each triangle's cell range: count, then fill (compressed rows).
  offsets_.assign(std::size_t(cells_) * std::size_t(cells_) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (uint32_t t = 0; t < triangles.size(); ++t) {
      glm::dvec2 lo = uv[triangles[t][0]], hi = lo;
      for (uint32_t v : triangles[t]) {
        lo = glm::min(lo, uv[v]);
        hi = glm::max(hi, uv[v]);
      }
      for (int y = clampCell(lo.y, min_.y); y <= clampCell(hi.y, min_.y); ++y)
        for (int x = clampCell(lo.x, min_.x); x <= clampCell(hi.x, min_.x); ++x) {
          if (pass == 0) ++offsets_[cellOf(x, y) + 1];
          else entries_[fill[cellOf(x, y)]++] = t;
        }
    }
    if (pass == 0) {
      for (std::size_t c = 0; c + 1 < offsets_.size(); ++c) offsets_[c + 1] += offsets_[c];
      entries_.resize(offsets_.back());
    }
  }
}

int UvLocator::clampCell(double coordinate, double low) const {
  return std::clamp(int(std::floor((coordinate - low) / cellSize_)), 0, cells_ - 1);
}

glm::dvec3 UvLocator::barycentricOf(uint32_t t, const glm::dvec2& p) const {
  const glm::dvec2 a = uv_[triangles_[t][0]], b = uv_[triangles_[t][1]], c = uv_[triangles_[t][2]];
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::abs(area) < 1e-300) return glm::dvec3(-1.0);  // a degenerate triangle contains nothing
  const double wb = ((p.x - a.x) * (c.y - a.y) - (p.y - a.y) * (c.x - a.x)) / area;
  const double wc = ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) / area;
  return {1.0 - wb - wc, wb, wc};
}

UvLocator::Location UvLocator::locate(const glm::dvec2& p) const {
  // Search rings of cells outward until a containing triangle, or the least-outside one once
  // a ring beyond the first hit has been searched.
  const int cx = clampCell(p.x, min_.x), cy = clampCell(p.y, min_.y);
  Location best{0, {1.0, 0.0, 0.0}};
  double bestOutside = std::numeric_limits<double>::infinity();
  for (int ring = 0; ring < cells_; ++ring) {
    for (int y = cy - ring; y <= cy + ring; ++y)
      for (int x = cx - ring; x <= cx + ring; ++x) {
        if (x < 0 || y < 0 || x >= cells_ || y >= cells_) continue;
        if (std::max(std::abs(x - cx), std::abs(y - cy)) != ring) continue;
        for (uint32_t slot = offsets_[cellOf(x, y)]; slot < offsets_[cellOf(x, y) + 1]; ++slot) {
          const uint32_t t = entries_[slot];
          const glm::dvec3 w = barycentricOf(t, p);
          const double outside = -std::min({w.x, w.y, w.z, 0.0});
          if (outside < bestOutside) {
            bestOutside = outside;
            best = {t, w};
          }
        }
      }
    if (bestOutside == 0.0 || (bestOutside < std::numeric_limits<double>::infinity() && ring > 0)) break;
  }
  glm::dvec3 w = glm::max(best.barycentric, glm::dvec3(0.0));
  best.barycentric = w / (w.x + w.y + w.z);
  return best;
}

}  // namespace cubist::detail
