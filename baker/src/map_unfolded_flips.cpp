// Grid triangles turned over in M's unfolding (see polycube_map.h).
#include <array>
#include <vector>

#include <glm/geometric.hpp>

#include "cubist/baker/polycube_map.h"

namespace cubist {
namespace {

// Where a grid triangle's corners lie on M: on one triangle, on two sharing an edge, or
// elsewhere (three triangles, or two that meet at a vertex), which is not measured.
enum class Lie { one, two, unmeasured };

// Point x of M's triangle `from`, turned about the edge (p, q) it shares with `into` into the
// plane of `into`.
glm::dvec3 turnedInto(const TriangleMesh& mesh, uint32_t into, uint32_t from, uint32_t p, uint32_t q, const glm::dvec3& x) {
  const glm::dvec3 P = mesh.positions[p], edge = glm::normalize(mesh.positions[q] - P);
  const auto across = [&](uint32_t t) {  // the unit direction into t, square to the edge
    uint32_t opposite = 0;
    for (uint32_t v : mesh.triangles[t])
      if (v != p && v != q) opposite = v;
    const glm::dvec3 d = mesh.positions[opposite] - P;
    return glm::normalize(d - glm::dot(d, edge) * edge);
  };
  const glm::dvec3 d = x - P;
  return P + glm::dot(d, edge) * edge - glm::dot(d, across(from)) * across(into);
}

}  // namespace

UnfoldedFlips unfoldedFlips(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  UnfoldedFlips result;
  const auto& quads = grid.domain.quads;
  std::vector<std::vector<uint32_t>> perQuad(quads.size());
  std::size_t measured = 0;
#pragma omp parallel for schedule(static) reduction(+ : measured)
  for (std::size_t q = 0; q < quads.size(); ++q)
    for (uint32_t half = 0; half < 2; ++half) {
      const auto& c = quads[q];
      const std::array<uint32_t, 3> corners = half == 0 ? std::array{c[0], c[1], c[2]} : std::array{c[0], c[2], c[3]};
      std::array<glm::dvec3, 3> x;
      const uint32_t first = map.meshTriangle[corners[0]];
      uint32_t second = first;
      for (uint32_t k = 0; k < 3; ++k) {
        x[k] = map.position[corners[k]];
        if (const uint32_t t = map.meshTriangle[corners[k]]; t != first) second = second == first || second == t ? t : UINT32_MAX;
      }
      if (second == UINT32_MAX) continue;  // three triangles
      if (second != first) {
        std::array<uint32_t, 2> shared{};
        int count = 0;
        for (uint32_t a : mesh.triangles[first])
          for (uint32_t b : mesh.triangles[second])
            if (a == b && count < 2) shared[std::size_t(count++)] = a;
        if (count != 2) continue;  // they meet at a vertex only
        for (uint32_t k = 0; k < 3; ++k)
          if (map.meshTriangle[corners[k]] == second) x[k] = turnedInto(mesh, first, second, shared[0], shared[1], x[k]);
      }
      ++measured;
      const auto& f = mesh.triangles[first];
      const glm::dvec3 normal = glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]], mesh.positions[f[2]] - mesh.positions[f[0]]);
      if (!(glm::dot(glm::cross(x[1] - x[0], x[2] - x[0]), normal) > 0.0)) perQuad[q].push_back(uint32_t(2 * q + half));
    }
  result.measured = measured;
  for (const auto& found : perQuad) result.flipped.insert(result.flipped.end(), found.begin(), found.end());
  return result;
}

}  // namespace cubist
