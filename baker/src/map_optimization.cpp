// Distortion optimisation of phi on S_n, after the paper's smoothing (beyond the paper).
//
// The uniform-Laplacian smoothing of 3.2.5 is a local clean-up: run long, it drifts (the
// Dirichlet energy of a sphere-to-sphere map is invariant under Moebius transformations, so
// the grid slides off the ears). This stage instead lowers the very measures the report
// gives, sum over grid triangles of A_P * (angle + area distortion), whose area term keeps
// the grid from collapsing and whose 1/(s1 s2) terms are a barrier against flips. Vertices
// move in M's tangent plane and are projected back onto M; they are updated in independent
// sets (no two share a triangle), so each accepted move lowers the total energy exactly.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "cubist/baker/polycube_map.h"
#include "mesh_projector.h"

namespace cubist {
namespace {

using detail::Adjacency;
using detail::MeshProjector;

struct GridTriangle {
  std::array<uint32_t, 3> v;
  double u1, u2, v2;  // the domain triangle in its own orthonormal frame
  double area;
};

std::vector<GridTriangle> gridTriangles(const GridSurface& grid) {
  std::vector<GridTriangle> triangles;
  const auto& P = grid.domain.positions;
  const auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    const glm::dvec3 e1 = P[b] - P[a], e2 = P[c] - P[a];
    const glm::dvec3 x = glm::normalize(e1);
    const glm::dvec3 y = glm::normalize(e2 - glm::dot(e2, x) * x);
    triangles.push_back({{a, b, c}, glm::length(e1), glm::dot(e2, x), glm::dot(e2, y),
                         0.5 * glm::length(glm::cross(e1, e2))});
  };
  for (const auto& q : grid.domain.quads) {
    add(q[0], q[1], q[2]);
    add(q[0], q[2], q[3]);
  }
  return triangles;
}

class DistortionEnergy {
public:
  DistortionEnergy(const std::vector<GridTriangle>& triangles, double areaWeight)
      : triangles_(triangles), areaWeight_(areaWeight) {}

  void setScale(double imageToDomainArea) { scale_ = imageToDomainArea; }

  // One triangle's energy with its corners at a, b, c; `up` is M's normal there.
  double operator()(const GridTriangle& t, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                    const glm::dvec3& up) const {
    const glm::dvec3 E1 = b - a, E2 = c - a;
    const double ratio = 0.5 * glm::dot(glm::cross(E1, E2), up) / t.area / scale_;  // s1 s2, signed
    if (!(ratio > 1e-6)) return t.area * (1e6 + 1e6 * std::max(0.0, -ratio));  // flipped: a wall
    const glm::dvec3 ju = E1 / t.u1;
    const glm::dvec3 jv = (E2 - ju * t.u2) / t.v2;
    const double frobenius = (glm::dot(ju, ju) + glm::dot(jv, jv)) / scale_;  // s1^2 + s2^2
    const double angle = 0.5 * frobenius / ratio;                              // (s1/s2 + s2/s1) / 2
    const double area = 0.5 * (ratio + 1.0 / ratio);
    return t.area * (angle + areaWeight_ * area);
  }

  const std::vector<GridTriangle>& triangles() const { return triangles_; }

private:
  const std::vector<GridTriangle>& triangles_;
  double areaWeight_;
  double scale_ = 1.0;
};

// Greedy colouring so that no two vertices of one triangle share a colour.
std::vector<std::vector<uint32_t>> independentSets(std::size_t vertexCount, const Adjacency& trianglesOf,
                                                   const std::vector<GridTriangle>& triangles) {
  std::vector<int> colour(vertexCount, -1);
  std::vector<std::vector<uint32_t>> sets;
  std::vector<char> used;
  for (uint32_t v = 0; v < vertexCount; ++v) {
    used.assign(sets.size() + 1, 0);
    for (uint32_t slot = trianglesOf.offsets[v]; slot < trianglesOf.offsets[v + 1]; ++slot)
      for (uint32_t w : triangles[trianglesOf.items[slot]].v)
        if (colour[w] >= 0) used[std::size_t(colour[w])] = 1;
    const int c = int(std::find(used.begin(), used.end(), 0) - used.begin());
    colour[v] = c;
    if (std::size_t(c) == sets.size()) sets.emplace_back();
    sets[std::size_t(c)].push_back(v);
  }
  return sets;
}

}  // namespace

OptimizationResult optimizeMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                               const OptimizationOptions& options) {
  const std::vector<GridTriangle> triangles = gridTriangles(grid);
  const std::size_t n = map.position.size();
  Adjacency trianglesOf;
  trianglesOf.build(n, [&](auto add) {
    for (uint32_t t = 0; t < triangles.size(); ++t)
      for (uint32_t v : triangles[t].v) add(v, t);
  });
  const auto sets = independentSets(n, trianglesOf, triangles);
  const MeshProjector projector(mesh);
  DistortionEnergy energy(triangles, options.areaWeight);

  const auto normalAt = [&](uint32_t v) { return projector.normal(map.meshTriangle[v]); };
  // The energy of the triangles around v with v moved to x (normals from M at the corners).
  const auto localEnergy = [&](uint32_t v, const glm::dvec3& x, const glm::dvec3& up) {
    double e = 0.0;
    for (uint32_t slot = trianglesOf.offsets[v]; slot < trianglesOf.offsets[v + 1]; ++slot) {
      const GridTriangle& t = triangles[trianglesOf.items[slot]];
      const auto at = [&](int c) { return t.v[c] == v ? x : map.position[t.v[c]]; };
      e += energy(t, at(0), at(1), at(2), up);
    }
    return e;
  };
  const auto totalEnergy = [&] {
    double imageArea = 0.0, domainArea = 0.0;
    for (const GridTriangle& t : triangles) {
      imageArea += 0.5 * glm::length(glm::cross(map.position[t.v[1]] - map.position[t.v[0]],
                                                map.position[t.v[2]] - map.position[t.v[0]]));
      domainArea += t.area;
    }
    energy.setScale(imageArea / domainArea);
    double e = 0.0;
#pragma omp parallel for reduction(+ : e)
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const GridTriangle& t = triangles[i];
      const glm::dvec3 up = normalAt(t.v[0]) + normalAt(t.v[1]) + normalAt(t.v[2]);
      e += energy(t, map.position[t.v[0]], map.position[t.v[1]], map.position[t.v[2]], up);
    }
    return e;
  };

  OptimizationResult result;
  result.energyBefore = result.energyAfter = totalEnergy();
  for (int sweep = 1; sweep <= options.maxSweeps; ++sweep) {
    for (const std::vector<uint32_t>& set : sets) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < set.size(); ++i) {
        const uint32_t v = set[i];
        const glm::dvec3 x = map.position[v], up = normalAt(v);
        double edge = 0.0;
        int edges = 0;
        for (uint32_t slot = trianglesOf.offsets[v]; slot < trianglesOf.offsets[v + 1]; ++slot)
          for (uint32_t w : triangles[trianglesOf.items[slot]].v)
            if (w != v) edge += glm::length(map.position[w] - x), ++edges;
        edge /= std::max(edges, 1);
        const auto [t1, t2] = detail::tangentBasis(up);
        const double h = 1e-3 * edge, e0 = localEnergy(v, x, up);
        const glm::dvec2 g((localEnergy(v, x + h * t1, up) - localEnergy(v, x - h * t1, up)) / (2 * h),
                           (localEnergy(v, x + h * t2, up) - localEnergy(v, x - h * t2, up)) / (2 * h));
        const double gl = glm::length(g);
        if (!(gl > 0.0)) continue;
        const glm::dvec3 direction = -(g.x * t1 + g.y * t2) / gl;
        double step = options.maxStep * edge;
        for (int tries = 0; tries < 6; ++tries, step *= 0.5) {
          uint32_t triangle = map.meshTriangle[v];
          const glm::dvec3 moved = projector.project(x + step * direction, triangle);
          if (localEnergy(v, moved, projector.normal(triangle)) < e0) {
            map.position[v] = moved;
            map.meshTriangle[v] = triangle;
            break;
          }
        }
      }
    }
    const double e = totalEnergy();
    result.sweeps = sweep;
    const bool stalled = e > result.energyAfter * (1.0 - options.minImprovement);
    result.energyAfter = e;
    if (stalled) break;
  }
  return result;
}

}  // namespace cubist
