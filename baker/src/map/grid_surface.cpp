#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <glm/matrix.hpp>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/error.h"

namespace cubist {

uint64_t gridLatticeKey(const Polycube& polycube, int resolution, const glm::dvec3& position) {
  const double scale = double(polycube.baseSplit * resolution) / polycube.cellSize;
  const glm::dvec3 q = glm::transpose(polycube.rotation) * (position - polycube.origin) * scale;
  const auto key = [](double x) { return uint64_t(int64_t(std::llround(x)) + (1ll << 20)) & 0x1fffff; };
  return (key(q.x) << 42) | (key(q.y) << 21) | key(q.z);
}

GridSurface refinePolycubeSurface(const Polycube& polycube, const PolycubeSurface& surface, int levels) {
  CUBIST_ASSERT(levels >= 0 && levels <= 8, "levels within 0..8");
  GridSurface grid;
  const int r = 1 << levels;
  grid.resolution = r;
  // Grid vertices sit on the lattice refined baseSplit * r times: weld on integer keys.
  const double scale = double(polycube.baseSplit * r) / polycube.cellSize;
  // Only a base quad's border can be shared with another quad, so only border vertices go
  // through the weld table; interior ones are new by construction.
  std::unordered_map<uint64_t, uint32_t> vertexOfKey;
  vertexOfKey.reserve(surface.mesh.quads.size() * std::size_t(2 * r));
  const std::size_t perQuad = std::size_t((r + 1) * (r + 1));
  grid.domain.positions.reserve(surface.mesh.quads.size() * std::size_t(r * r) + 2);  // V = F + 2 - 2g
  grid.vertexUv.reserve(grid.domain.positions.capacity());
  grid.vertexBaseFace.reserve(grid.domain.positions.capacity());
  grid.domain.quads.reserve(surface.mesh.quads.size() * std::size_t(r * r));
  grid.quadBaseFace.reserve(grid.domain.quads.capacity());
  auto vertexAt = [&](const glm::dvec3& p, uint32_t face, glm::dvec2 uv, bool border) {
    const glm::dvec3 q = glm::transpose(polycube.rotation) * (p - polycube.origin) * scale;
    const uint32_t next = uint32_t(grid.domain.positions.size());
    if (border) {
      const auto [it, inserted] = vertexOfKey.try_emplace(gridLatticeKey(polycube, r, p), next);
      if (!inserted) return it->second;
    }
    const glm::dvec3 lattice(double(std::llround(q.x)), double(std::llround(q.y)), double(std::llround(q.z)));
    grid.domain.positions.push_back(polycube.origin + polycube.rotation * (lattice / scale));
    grid.vertexUv.push_back(uv);
    grid.vertexBaseFace.push_back(face);
    return next;
  };
  for (uint32_t f = 0; f < surface.mesh.quads.size(); ++f) {
    const auto& quad = surface.mesh.quads[f];
    const glm::dvec3 a = surface.mesh.positions[quad[0]], b = surface.mesh.positions[quad[1]],
                     d = surface.mesh.positions[quad[3]];
    std::vector<uint32_t> ids(perQuad);
    for (int j = 0; j <= r; ++j)
      for (int i = 0; i <= r; ++i) {
        const glm::dvec2 uv(double(i) / r, double(j) / r);
        const bool border = i == 0 || j == 0 || i == r || j == r;
        ids[std::size_t(j * (r + 1) + i)] = vertexAt(a + (b - a) * uv.x + (d - a) * uv.y, f, uv, border);
      }
    for (int j = 0; j < r; ++j)
      for (int i = 0; i < r; ++i) {
        const auto at = [&](int di, int dj) { return ids[std::size_t((j + dj) * (r + 1) + i + di)]; };
        grid.domain.quads.push_back({at(0, 0), at(1, 0), at(1, 1), at(0, 1)});
        grid.quadBaseFace.push_back(f);
      }
  }
  return grid;
}

QuadMesh mappedGrid(const GridSurface& grid, const MapSamples& map) {
  return {map.position, grid.domain.quads};
}

std::vector<uint32_t> nearestGridVertices(const GridSurface& grid, const std::vector<glm::dvec3>& points) {
  std::vector<uint32_t> nearest;
  const auto& P = grid.domain.positions;
  for (const glm::dvec3& p : points) {
    uint32_t best = 0;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (uint32_t v = 0; v < P.size(); ++v) {
      const double d = glm::dot(P[v] - p, P[v] - p);
      if (d < bestDistance) bestDistance = d, best = v;
    }
    nearest.push_back(best);
  }
  std::sort(nearest.begin(), nearest.end());
  nearest.erase(std::unique(nearest.begin(), nearest.end()), nearest.end());
  return nearest;
}

}  // namespace cubist
