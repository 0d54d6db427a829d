#pragma once
// Point location in a planar triangulation (a patch's disc map) through a uniform grid.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace cubist::detail {

class UvLocator {
public:
  UvLocator(const std::vector<glm::dvec2>& uv, const std::vector<std::array<uint32_t, 3>>& triangles);

  struct Location {
    uint32_t triangle;
    glm::dvec3 barycentric;
  };
  // The triangle containing p; if p falls outside every triangle (just outside the disc's
  // boundary polygon), the nearest triangle with p clamped onto it.
  Location locate(const glm::dvec2& p) const;

private:
  glm::dvec3 barycentricOf(uint32_t t, const glm::dvec2& p) const;
  std::size_t cellOf(int x, int y) const { return std::size_t(y) * std::size_t(cells_) + std::size_t(x); }
  int clampCell(double coordinate, double low) const;

  const std::vector<glm::dvec2>& uv_;
  const std::vector<std::array<uint32_t, 3>>& triangles_;
  glm::dvec2 min_{0.0}, max_{0.0};
  int cells_ = 1;
  double cellSize_ = 1.0;
  std::vector<uint32_t> offsets_, entries_;
};

}  // namespace cubist::detail
