// Local untangling of the folds the smoothing leaves (see polycube_map.h).
#include <algorithm>

#include <glm/geometric.hpp>

#include "cubist/baker/polycube_map.h"
#include "mesh_projector.h"

namespace cubist {

using detail::Adjacency;
using detail::MeshProjector;

UntangleResult untangleMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                           const UntangleOptions& options) {
  UntangleResult result;
  std::vector<uint32_t> flipped = flippedGridTriangles(mesh, grid, map);
  result.flipsBefore = result.flipsAfter = flipped.size();
  if (flipped.empty()) return result;

  const std::size_t n = map.position.size();
  Adjacency neighbours;  // grid edges, each once per direction
  neighbours.build(n, [&](auto add) {
    for (const auto& q : grid.domain.quads)
      for (int c = 0; c < 4; ++c) add(q[c], q[(c + 1) % 4]), add(q[(c + 1) % 4], q[c]);
  });
  const auto triangleCorners = [&](uint32_t t) {
    const auto& q = grid.domain.quads[t / 2];
    return t % 2 == 0 ? std::array<uint32_t, 3>{q[0], q[1], q[2]} : std::array<uint32_t, 3>{q[0], q[2], q[3]};
  };
  const MeshProjector projector(mesh);
  MapSamples best = map;  // the fewest flips so far
  std::vector<uint8_t> inRegion(n, 0);
  std::vector<glm::dvec3> next;
  for (int round = 0; round < options.maxRounds && !flipped.empty(); ++round) {
    // The region: the flipped triangles' corners and `rings` rings of neighbours around them.
    std::vector<uint32_t> region;
    for (uint32_t t : flipped)
      for (uint32_t v : triangleCorners(t))
        if (!inRegion[v]) inRegion[v] = 1, region.push_back(v);
    for (int ring = 0; ring < options.firstRings + round; ++ring) {
      const std::size_t size = region.size();
      for (std::size_t i = 0; i < size; ++i)
        for (uint32_t slot = neighbours.offsets[region[i]]; slot < neighbours.offsets[region[i] + 1]; ++slot)
          if (const uint32_t w = neighbours.items[slot]; !inRegion[w]) inRegion[w] = 1, region.push_back(w);
    }
    next.resize(region.size());
    for (int step = 0; step < options.stepsPerRound; ++step) {
      for (std::size_t i = 0; i < region.size(); ++i) {
        const uint32_t v = region[i];
        glm::dvec3 sum(0.0);
        for (uint32_t slot = neighbours.offsets[v]; slot < neighbours.offsets[v + 1]; ++slot)
          sum += map.position[neighbours.items[slot]];
        const double count = double(neighbours.offsets[v + 1] - neighbours.offsets[v]);
        const glm::dvec3 laplacian = map.position[v] - sum / count;
        const glm::dvec3 normal = projector.normal(map.meshTriangle[v]);
        next[i] = map.position[v] - options.step * (laplacian - glm::dot(laplacian, normal) * normal);
      }
      for (std::size_t i = 0; i < region.size(); ++i)
        map.position[region[i]] = projector.project(next[i], map.meshTriangle[region[i]]);
    }
    for (uint32_t v : region) inRegion[v] = 0;
    flipped = flippedGridTriangles(mesh, grid, map);
    if (flipped.size() < result.flipsAfter) {
      best = map;
      result.flipsAfter = flipped.size();
      result.rounds = round + 1;
    }
  }
  map = std::move(best);
  return result;
}

}  // namespace cubist
