#pragma once
// Internal to the polycube map: compressed adjacency lists, and projection onto M by walking
// from a vertex's previous triangle: a step moves a point by a fraction of a grid edge, so
// the new closest triangle is almost always within one ring of the old one, and a BVH query
// per vertex per step would cost ten times more.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/common/surface_query.h"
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

// Each grid vertex's neighbours along quad edges, quad by quad: an interior edge's two quads
// list it twice each way, so a neighbour appears twice (the untangling's results depend
// on this order and count).
inline Adjacency gridEdgeNeighbours(const GridSurface& grid) {
  Adjacency neighbours;
  neighbours.build(grid.domain.positions.size(), [&](auto add) {
    for (const auto& q : grid.domain.quads)
      for (int c = 0; c < 4; ++c) add(q[c], q[(c + 1) % 4]), add(q[(c + 1) % 4], q[c]);
  });
  return neighbours;
}

// Each grid vertex's grid triangles: quad q's are 2q = (q0, q1, q2) and 2q + 1 = (q0, q2, q3).
inline Adjacency gridTrianglesOfVertex(const GridSurface& grid) {
  Adjacency triangles;
  triangles.build(grid.domain.positions.size(), [&](auto add) {
    for (uint32_t q = 0; q < grid.domain.quads.size(); ++q) {
      const auto& c = grid.domain.quads[q];
      add(c[0], 2 * q), add(c[0], 2 * q + 1), add(c[1], 2 * q), add(c[2], 2 * q), add(c[2], 2 * q + 1),
          add(c[3], 2 * q + 1);
    }
  });
  return triangles;
}

// The items listed for any of `keys`, each once, in increasing order (the grid triangles around
// some grid vertices, say).
inline std::vector<uint32_t> itemsOf(const Adjacency& adjacency, const std::vector<uint32_t>& keys) {
  std::vector<uint32_t> items;
  for (uint32_t k : keys)
    items.insert(items.end(), adjacency.items.begin() + adjacency.offsets[k],
                 adjacency.items.begin() + adjacency.offsets[k + 1]);
  std::sort(items.begin(), items.end());
  items.erase(std::unique(items.begin(), items.end()), items.end());
  return items;
}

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
    frames_.resize(mesh.triangles.size());
    vertexNormals_.assign(mesh.positions.size(), glm::dvec3(0.0));
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& f = mesh.triangles[t];
      const glm::dvec3 a = mesh.positions[f[0]], e1 = mesh.positions[f[1]] - a, e2 = mesh.positions[f[2]] - a;
      const glm::dvec3 n = glm::cross(e1, e2);
      for (uint32_t v : f) vertexNormals_[v] += n;  // area-weighted
      const double length = glm::length(n);
      TriangleFrame& frame = frames_[t];
      frame.origin = a;
      if (!(length > 0.0)) continue;  // degenerate: zero normal and duals, so every point walks
      frame.normal = n / length;
      // Dual vectors in the plane: dot(e1, firstDual) = 1, dot(e2, firstDual) = 0, and so on.
      frame.firstDual = glm::cross(e2, frame.normal) / length;
      frame.secondDual = glm::cross(frame.normal, e1) / length;
    }
  }

  // Closest point on M to p, searching outward from triangle `t` (updated in place).
  glm::dvec3 project(const glm::dvec3& p, uint32_t& t) const {
    // Most steps stay inside their triangle: its closest point is then the point's foot on
    // the triangle's plane, and final. Precomputed dual vectors make that test a few dot
    // products; the walk below does the general closest-point search.
    glm::dvec3 weights;
    if (footInside(p, t, weights)) return foot(p, t);
    // It left t across one edge: then its foot most often lies in the triangle across that edge.
    const int below = int(weights.x <= 0.0) + int(weights.y <= 0.0) + int(weights.z <= 0.0);
    if (below == 1) {
      const int corner = weights.x <= 0.0 ? 0 : weights.y <= 0.0 ? 1 : 2;
      const auto& f = mesh_.triangles[t];
      const uint32_t a = f[std::size_t(corner + 1) % 3], b = f[std::size_t(corner + 2) % 3];
      for (uint32_t slot = trianglesOfVertex_.offsets[a]; slot < trianglesOfVertex_.offsets[a + 1]; ++slot) {
        const uint32_t across = trianglesOfVertex_.items[slot];
        const auto& g = mesh_.triangles[across];
        if (across == t || (g[0] != b && g[1] != b && g[2] != b)) continue;
        if (footInside(p, across, weights)) {
          t = across;
          return foot(p, t);
        }
        break;
      }
    }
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

  // Starts loading triangle t's frame (each cache line it touches), for a caller that knows t
  // ahead of its project() call.
  void prefetch(uint32_t t) const {
    const char* frame = reinterpret_cast<const char*>(&frames_[t]);
    __builtin_prefetch(frame);
    __builtin_prefetch(frame + 64);
    __builtin_prefetch(frame + sizeof(TriangleFrame) - 1);
  }

  // Unit normal of triangle t (zero for a degenerate one).
  const glm::dvec3& normal(uint32_t t) const { return frames_[t].normal; }
  // The first of M's triangles (by index) with vertex v as a corner.
  uint32_t firstTriangleOf(uint32_t v) const { return trianglesOfVertex_.items[trianglesOfVertex_.offsets[v]]; }

  // M's normal at p on triangle t, interpolated from area-weighted vertex normals (not unit):
  // unlike normal(t), it changes little when p crosses from one triangle into the next.
  glm::dvec3 smoothNormal(const glm::dvec3& p, uint32_t t) const {
    glm::dvec3 w;
    footInside(p, t, w);
    w = glm::max(w, glm::dvec3(0.0));
    const auto& f = mesh_.triangles[t];
    return w.x * vertexNormals_[f[0]] + w.y * vertexNormals_[f[1]] + w.z * vertexNormals_[f[2]];
  }

private:
  // Whether p's foot on triangle t's plane lies inside t; `weights` are its barycentric ones.
  bool footInside(const glm::dvec3& p, uint32_t t, glm::dvec3& weights) const {
    const TriangleFrame& frame = frames_[t];
    const glm::dvec3 offset = p - frame.origin;
    weights.y = glm::dot(offset, frame.firstDual);
    weights.z = glm::dot(offset, frame.secondDual);
    weights.x = 1.0 - weights.y - weights.z;
    return weights.x > 0.0 && weights.y > 0.0 && weights.z > 0.0;
  }
  glm::dvec3 foot(const glm::dvec3& p, uint32_t t) const {
    const TriangleFrame& frame = frames_[t];
    return p - glm::dot(p - frame.origin, frame.normal) * frame.normal;
  }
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

  struct TriangleFrame {
    glm::dvec3 origin{0.0}, firstDual{0.0}, secondDual{0.0}, normal{0.0};
  };

  const TriangleMesh& mesh_;
  Adjacency trianglesOfVertex_;
  std::vector<TriangleFrame> frames_;
  std::vector<glm::dvec3> vertexNormals_;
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
  // Most grid vertices have four neighbours: a product by 1/4 is the same number as the
  // quotient by 4, without a division's latency in the smoothing's innermost loop.
  const uint32_t count = neighbours.offsets[v + 1] - neighbours.offsets[v];
  const glm::dvec3 mean = count == 4 ? sum * 0.25 : sum / double(count);
  const glm::dvec3 laplacian = position[v] - mean;
  const glm::dvec3& normal = projector.normal(triangle);
  return position[v] - step * (laplacian - glm::dot(laplacian, normal) * normal);
}

}  // namespace cubist::detail
