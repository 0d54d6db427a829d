#pragma once
// Internal to the polycube map: compressed adjacency lists, and projection onto M by walking
// from a vertex's previous triangle: a step moves a point by a fraction of a grid edge, so
// the new closest triangle is almost always within one ring of the old one, and a BVH query
// per vertex per step would cost ten times more.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>

#include "cubist/baker/surface_query.h"
#include "cubist/engine/mesh.h"

namespace cubist::detail {

struct Adjacency {
  std::vector<uint32_t> offsets, items;
  template <typename Each>
  void build(std::size_t n, Each each) {
    offsets.assign(n + 1, 0);
    each([&](uint32_t a, uint32_t) { ++offsets[a + 1]; });
    for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
    items.resize(offsets[n]);
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    each([&](uint32_t a, uint32_t b) { items[fill[a]++] = b; });
  }
};

// An orthonormal basis (t1, t2) of the plane with unit normal n.
inline std::array<glm::dvec3, 2> tangentBasis(const glm::dvec3& n) {
  const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 t1 = glm::normalize(glm::cross(n, helper));
  return {t1, glm::cross(n, t1)};
}

class MeshProjector {
public:
  explicit MeshProjector(const TriangleMesh& mesh) : mesh_(mesh) {
    trianglesOfVertex_.build(mesh.positions.size(), [&](auto add) {
      for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
        for (uint32_t v : mesh.triangles[t]) add(v, t);
    });
    normals_.resize(mesh.triangles.size());
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& f = mesh.triangles[t];
      const glm::dvec3 n = glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]], mesh.positions[f[2]] - mesh.positions[f[0]]);
      const double length = glm::length(n);
      normals_[t] = length > 0.0 ? n / length : n;
    }
  }

  // Closest point on M to p, searching outward from triangle `t` (updated in place).
  glm::dvec3 project(const glm::dvec3& p, uint32_t& t) const {
    // Most steps stay inside their triangle: its closest point is then interior and final.
    const glm::dvec3 w = barycentricOf(p, t);
    if (w.x > 0.0 && w.y > 0.0 && w.z > 0.0) return pointAt(t, w);
    double best = distanceTo(p, t);
    for (int walk = 0; walk < 16; ++walk) {
      const uint32_t start = t;
      for (uint32_t v : mesh_.triangles[start])
        for (uint32_t slot = trianglesOfVertex_.offsets[v]; slot < trianglesOfVertex_.offsets[v + 1]; ++slot) {
          const uint32_t candidate = trianglesOfVertex_.items[slot];
          const double d = distanceTo(p, candidate);
          if (d < best) {
            best = d;
            t = candidate;
          }
        }
      if (t == start) break;
    }
    return pointOn(p, t);
  }

  // Unit normal of triangle t (zero for a degenerate one).
  const glm::dvec3& normal(uint32_t t) const { return normals_[t]; }

private:
  glm::dvec3 barycentricOf(const glm::dvec3& p, uint32_t t) const {
    const auto& f = mesh_.triangles[t];
    return closestPointBarycentric(p, mesh_.positions[f[0]], mesh_.positions[f[1]], mesh_.positions[f[2]]);
  }
  glm::dvec3 pointAt(uint32_t t, const glm::dvec3& w) const {
    const auto& f = mesh_.triangles[t];
    return w.x * mesh_.positions[f[0]] + w.y * mesh_.positions[f[1]] + w.z * mesh_.positions[f[2]];
  }
  glm::dvec3 pointOn(const glm::dvec3& p, uint32_t t) const { return pointAt(t, barycentricOf(p, t)); }
  double distanceTo(const glm::dvec3& p, uint32_t t) const {
    const glm::dvec3 d = pointOn(p, t) - p;
    return glm::dot(d, d);
  }

  const TriangleMesh& mesh_;
  Adjacency trianglesOfVertex_;
  std::vector<glm::dvec3> normals_;
};

// Where one explicit smoothing step takes grid vertex v before it is projected back onto M:
// its uniform Laplacian, restricted to the tangent plane of the triangle it lies on, scaled by
// `step`. Shared by the global smoothing and the untangling.
inline glm::dvec3 tangentialLaplacianStep(const std::vector<glm::dvec3>& position, const Adjacency& neighbours,
                                          const MeshProjector& projector, uint32_t v, uint32_t triangle,
                                          double step) {
  glm::dvec3 sum(0.0);
  for (uint32_t slot = neighbours.offsets[v]; slot < neighbours.offsets[v + 1]; ++slot)
    sum += position[neighbours.items[slot]];
  const glm::dvec3 laplacian = position[v] - sum / double(neighbours.offsets[v + 1] - neighbours.offsets[v]);
  const glm::dvec3& normal = projector.normal(triangle);
  return position[v] - step * (laplacian - glm::dot(laplacian, normal) * normal);
}

}  // namespace cubist::detail
