// Grid triangles turned over in M's unfolding (see polycube_map.h).
#include <algorithm>
#include <array>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <omp.h>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/unfolded_flips.h"

namespace cubist {
namespace {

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

// Whether a grid triangle is turned over in the unfolding of its corners' triangles of M;
// nothing where they are three, or two meeting at a vertex only.
std::optional<bool> turnedOver(const TriangleMesh& mesh, const MapSamples& map, const std::array<uint32_t, 3>& corners) {
  const uint32_t first = map.meshTriangle[corners[0]];
  uint32_t second = first;
  for (uint32_t v : corners)
    if (const uint32_t t = map.meshTriangle[v]; t != first) {
      if (second != first && second != t) return std::nullopt;
      second = t;
    }
  std::array<glm::dvec3, 3> x{map.position[corners[0]], map.position[corners[1]], map.position[corners[2]]};
  if (second != first) {
    std::array<uint32_t, 2> shared{};
    int count = 0;
    for (uint32_t a : mesh.triangles[first])
      for (uint32_t b : mesh.triangles[second])
        if (a == b && count < 2) shared[std::size_t(count++)] = a;
    if (count != 2) return std::nullopt;
    for (std::size_t k = 0; k < 3; ++k)
      if (map.meshTriangle[corners[k]] == second) x[k] = turnedInto(mesh, first, second, shared[0], shared[1], x[k]);
  }
  const auto& f = mesh.triangles[first];
  const glm::dvec3 normal =
      glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]], mesh.positions[f[2]] - mesh.positions[f[0]]);
  return !(glm::dot(glm::cross(x[1] - x[0], x[2] - x[0]), normal) > 0.0);
}

}  // namespace

std::optional<bool> gridTriangleTurnedOverOnM(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                              uint32_t triangle) {
  const auto& c = grid.domain.quads[triangle / 2];
  return turnedOver(mesh, map, triangle % 2 == 0 ? std::array{c[0], c[1], c[2]} : std::array{c[0], c[2], c[3]});
}

UnfoldedFlips unfoldedFlips(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  const auto& quads = grid.domain.quads;
  std::vector<std::vector<uint32_t>> perThread(static_cast<std::size_t>(omp_get_max_threads()));
  std::size_t measured = 0;
#pragma omp parallel reduction(+ : measured)
  {
    auto& found = perThread[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < quads.size(); ++q) {
      const auto& c = quads[q];
      for (uint32_t half = 0; half < 2; ++half) {
        const std::optional<bool> flipped =
            turnedOver(mesh, map, half == 0 ? std::array{c[0], c[1], c[2]} : std::array{c[0], c[2], c[3]});
        if (!flipped) continue;
        ++measured;
        if (*flipped) found.push_back(uint32_t(2 * q + half));
      }
    }
  }
  UnfoldedFlips result;
  result.measured = measured;
  for (const auto& part : perThread) result.flipped.insert(result.flipped.end(), part.begin(), part.end());
  std::sort(result.flipped.begin(), result.flipped.end());
  return result;
}

}  // namespace cubist
