// Global smoothing of phi on S_n (paper 3.2.5), projected back onto M by walking from each
// vertex's previous triangle: a step moves a point by a fraction of a grid edge, so the new
// closest triangle is almost always within one ring of the old one, and a BVH query per
// vertex per step would cost ten times more.
#include <algorithm>

#include <glm/geometric.hpp>

#include "cubist/baker/polycube_map.h"
#include "cubist/baker/surface_query.h"

namespace cubist {
namespace {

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

class MeshProjector {
public:
  explicit MeshProjector(const TriangleMesh& mesh) : mesh_(mesh) {
    trianglesOfVertex_.build(mesh.positions.size(), [&](auto add) {
      for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
        for (uint32_t v : mesh.triangles[t]) add(v, t);
    });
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

  glm::dvec3 normal(uint32_t t) const {
    const auto& f = mesh_.triangles[t];
    const glm::dvec3 n = glm::cross(mesh_.positions[f[1]] - mesh_.positions[f[0]], mesh_.positions[f[2]] - mesh_.positions[f[0]]);
    const double length = glm::length(n);
    return length > 0.0 ? n / length : n;
  }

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
};

}  // namespace

SmoothingResult smoothMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                          const SmoothingOptions& options) {
  const std::size_t n = map.position.size();
  Adjacency neighbours;
  neighbours.build(n, [&](auto add) {
    for (const auto& q : grid.domain.quads)
      for (int c = 0; c < 4; ++c) {
        add(q[c], q[(c + 1) % 4]);
        add(q[(c + 1) % 4], q[c]);
      }
  });
  // Each interior grid edge is shared by two quads; count it once per vertex.
  for (std::size_t v = 0; v < n; ++v) {
    auto begin = neighbours.items.begin() + neighbours.offsets[v], end = neighbours.items.begin() + neighbours.offsets[v + 1];
    std::sort(begin, end);
  }

  const MeshProjector projector(mesh);
  SmoothingResult result;
  result.angleBefore = result.angleAfter = distortionMetrics(mesh, grid, map).angleDistortion;
  MapSamples checkpoint = map;
  std::vector<glm::dvec3> next(n);
  for (int iteration = 1; iteration <= options.maxIterations; ++iteration) {
#pragma omp parallel for schedule(static)
    for (std::size_t v = 0; v < n; ++v) {
      glm::dvec3 sum(0.0);
      int count = 0;
      for (uint32_t slot = neighbours.offsets[v]; slot < neighbours.offsets[v + 1]; ++slot) {
        if (slot > neighbours.offsets[v] && neighbours.items[slot] == neighbours.items[slot - 1]) continue;
        sum += map.position[neighbours.items[slot]];
        ++count;
      }
      const glm::dvec3 laplacian = map.position[v] - sum / double(count);
      const glm::dvec3 normal = projector.normal(map.meshTriangle[v]);
      const glm::dvec3 tangential = laplacian - glm::dot(laplacian, normal) * normal;
      next[v] = projector.project(map.position[v] - options.step * tangential, map.meshTriangle[v]);
    }
    map.position.swap(next);
    if (iteration % options.checkEvery == 0 || iteration == options.maxIterations) {
      const double angle = distortionMetrics(mesh, grid, map).angleDistortion;
      if (angle > result.angleAfter - options.minImprovement) {
        if (angle > result.angleAfter) map = checkpoint;  // it got worse: keep the better map
        else result.angleAfter = angle, result.iterations = iteration;
        break;
      }
      result.angleAfter = angle;
      result.iterations = iteration;
      checkpoint = map;
    }
  }
  return result;
}

}  // namespace cubist
