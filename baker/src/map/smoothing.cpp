// Global smoothing of phi on S_n (paper 3.2.5), each step projected back onto M.
#include <algorithm>

#include <glm/geometric.hpp>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/smoothing.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/map/mesh_projector.h"

namespace cubist {

using detail::Adjacency;
using detail::MeshProjector;
using detail::tangentialLaplacianStep;

// The step waits mostly on loading the vertex's triangle frame (M's triangles are visited in
// grid order, not in their own); asking for it this many vertices ahead overlaps the loads
// (a distance chosen by timing: much further ahead, the prefetched lines are evicted again).
constexpr std::size_t kPrefetchDistance = 32;

namespace {

Adjacency uniqueGridNeighbours(const GridSurface& grid, std::size_t n) {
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
  return unique;
}

}  // namespace

SmoothingResult smoothMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                          const SmoothingOptions& options) {
  const std::size_t n = map.position.size();
  const Adjacency neighbours = uniqueGridNeighbours(grid, n);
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

SmoothingResult smoothMapAround(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                const std::vector<uint8_t>& moving, const std::vector<uint8_t>& held, int rings,
                                int iterations, double step) {
  const std::size_t n = map.position.size();
  const Adjacency neighbours = uniqueGridNeighbours(grid, n);
  std::vector<uint8_t> moves = moving;
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<uint8_t> grown = moves;
    for (std::size_t v = 0; v < n; ++v)
      if (moves[v])
        for (uint32_t k = neighbours.offsets[v]; k < neighbours.offsets[v + 1]; ++k) grown[neighbours.items[k]] = 1;
    moves = std::move(grown);
  }
  std::vector<uint32_t> region;
  for (uint32_t v = 0; v < n; ++v)
    if (moves[v] && (held.empty() || !held[v])) region.push_back(v);
  const MeshProjector projector(mesh);
  SmoothingResult result;
  result.angleBefore = distortionMetrics(mesh, grid, map).angleDistortion;
  const MapSamples before = map;
  std::vector<glm::dvec3> next(region.size());
  for (int iteration = 1; iteration <= iterations; ++iteration) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < region.size(); ++i)
      next[i] = projector.project(
          tangentialLaplacianStep(map.position, neighbours, projector, region[i], map.meshTriangle[region[i]], step),
          map.meshTriangle[region[i]]);
    for (std::size_t i = 0; i < region.size(); ++i) map.position[region[i]] = next[i];
  }
  result.iterations = iterations;
  result.angleAfter = distortionMetrics(mesh, grid, map).angleDistortion;
  if (result.angleAfter > result.angleBefore) {  // it got worse: keep the map as it was
    map = before;
    result.angleAfter = result.angleBefore;
    result.iterations = 0;
  }
  return result;
}

}  // namespace cubist
