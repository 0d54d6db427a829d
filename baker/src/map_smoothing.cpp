// Global smoothing of phi on S_n (paper 3.2.5), each step projected back onto M.
#include <algorithm>

#include <glm/geometric.hpp>

#include "cubist/baker/polycube_map.h"
#include "mesh_projector.h"

namespace cubist {

using detail::Adjacency;
using detail::MeshProjector;
using detail::tangentialLaplacianStep;

// The step waits mostly on loading the vertex's triangle frame (M's triangles are visited in
// grid order, not in their own); asking for it this many vertices ahead overlaps the loads
// (armadillo: 6.4 -> 5.0 s on two threads, 8.5 -> 6.5 s on one; 64 or more was slower).
constexpr std::size_t kPrefetchDistance = 32;

SmoothingResult smoothMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                          const SmoothingOptions& options) {
  const std::size_t n = map.position.size();
  Adjacency neighbours = detail::gridEdgeNeighbours(grid);
  // Each interior grid edge is shared by two quads; keep it once per vertex.
  Adjacency unique;
  unique.offsets.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) {
    auto begin = neighbours.items.begin() + neighbours.offsets[v], end = neighbours.items.begin() + neighbours.offsets[v + 1];
    std::sort(begin, end);
    const auto last = std::unique(begin, end);
    unique.items.insert(unique.items.end(), begin, last);
    unique.offsets[v + 1] = uint32_t(unique.items.size());
  }
  neighbours = std::move(unique);

  const MeshProjector projector(mesh);
  SmoothingResult result;
  result.angleBefore = result.angleAfter = distortionMetrics(mesh, grid, map).angleDistortion;
  MapSamples checkpoint = map;
  std::vector<glm::dvec3> next(n);
  for (int iteration = 1; iteration <= options.maxIterations; ++iteration) {
#pragma omp parallel for schedule(static)
    for (std::size_t v = 0; v < n; ++v) {
      if (v + kPrefetchDistance < n) projector.prefetch(map.meshTriangle[v + kPrefetchDistance]);
      next[v] = projector.project(
          tangentialLaplacianStep(map.position, neighbours, projector, uint32_t(v), map.meshTriangle[v], options.step),
          map.meshTriangle[v]);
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
