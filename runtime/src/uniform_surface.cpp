#include "uniform_surface.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "cubist/engine/asset.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist::runtime {
namespace {

// A shared vertex's key: a base vertex, a base edge's k-th point from its lower vertex id,
// or a face's interior point.
uint64_t cornerKey(uint32_t vertex) { return (uint64_t(0) << 62) | vertex; }
uint64_t edgeKey(uint32_t lo, uint32_t hi, uint32_t k) {
  return (uint64_t(1) << 62) | (uint64_t(lo) << 37) | (uint64_t(hi) << 12) | k;
}
uint64_t interiorKey(uint32_t face, uint32_t i, uint32_t j) {
  return (uint64_t(2) << 62) | (uint64_t(face) << 14) | (i << 7) | j;
}

}  // namespace

uint32_t farFieldLevel(float largestEdgeLevel) {
  for (uint32_t level : kUniformFarFieldLevels)
    if (largestEdgeLevel <= float(level)) return level;
  return 0;
}

UniformSurface tessellateUniform(const Asset& asset, const PatchMesh& patches, uint32_t level, bool displaced) {
  CUBIST_ASSERT(level >= 1 && level <= 64, "a uniform level of 1..64");
  CUBIST_ASSERT(patches.acc.patches.size() < (1u << 24) && asset.base.positions.size() < (1u << 25),
                "the keys have room for the mesh");
  displaced = displaced && asset.displacement.has_value();
  UniformSurface surface;
  surface.level = level;
  surface.displaced = displaced;
  std::vector<uint32_t> irregular(patches.acc.patches.size(), 0);
  for (const gpu::PatchRecord& r : patches.records) irregular[r.face] = r.irregular;
  std::unordered_map<uint64_t, uint32_t> index;
  std::vector<glm::vec3> normalSums;
  const float density = float(level);
  const uint32_t n = level;
  for (uint32_t face = 0; face < patches.acc.patches.size(); ++face) {
    const std::array<uint32_t, 4>& q = asset.base.quads[face];
    // The key of grid point (i, j): corners by base vertex (corner 0 at (0,0), 1 at (1,0),
    // 2 at (1,1), 3 at (0,1)), edge points by base edge and canonical index.
    const auto key = [&](uint32_t i, uint32_t j) -> uint64_t {
      if ((i == 0 || i == n) && (j == 0 || j == n))
        return cornerKey(q[i == 0 ? (j == 0 ? 0 : 3) : (j == 0 ? 1 : 2)]);
      uint32_t a, b, t;  // the edge's corners in increasing u or v, and the index along it
      if (j == 0) a = q[0], b = q[1], t = i;
      else if (j == n) a = q[3], b = q[2], t = i;
      else if (i == 0) a = q[0], b = q[3], t = j;
      else if (i == n) a = q[1], b = q[2], t = j;
      else return interiorKey(face, i, j);
      return a < b ? edgeKey(a, b, t) : edgeKey(b, a, n - t);
    };
    std::vector<uint32_t> grid((n + 1) * (n + 1));
    for (uint32_t j = 0; j <= n; ++j)
      for (uint32_t i = 0; i <= n; ++i) {
        const float u = float(i) / float(n), v = float(j) / float(n);
        glm::vec3 normal;
        glm::vec3 position;
        if (displaced) {
          normal = glm::normalize(displacedNormal(asset, patches.acc, face, u, v, density));
        } else {
          const AccSample s = evaluate(patches.acc, face, u, v);
          normal = s.normal;
          position = s.position;
        }
        const auto [it, inserted] = index.emplace(key(i, j), uint32_t(surface.vertices.size()));
        if (inserted) {
          if (displaced) position = displacedPosition(asset, patches.acc, face, u, v, density);
          surface.vertices.push_back({position, normal, asset.base.quadSquare[face], irregular[face]});
          normalSums.push_back(normal);
        } else {
          normalSums[it->second] += normal;
        }
        grid[j * (n + 1) + i] = it->second;
      }
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t a = grid[j * (n + 1) + i], b = grid[j * (n + 1) + i + 1];
        const uint32_t c = grid[(j + 1) * (n + 1) + i + 1], d = grid[(j + 1) * (n + 1) + i];
        for (uint32_t v : {a, b, c, a, c, d}) surface.indices.push_back(v);
      }
  }
  for (std::size_t v = 0; v < surface.vertices.size(); ++v) {
    const float length = glm::length(normalSums[v]);
    if (length > 0.0f) surface.vertices[v].normal = normalSums[v] / length;
  }
  return surface;
}

}  // namespace cubist::runtime
