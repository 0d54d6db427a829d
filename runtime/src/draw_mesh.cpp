#include "draw_mesh.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

#include <glm/geometric.hpp>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"

namespace cubist::runtime {
namespace {

void validate(const AssetBaseMesh& base) {
  if (base.quads.empty()) throw InputError("asset has no base quads; nothing to draw");
  if (base.quadSquare.size() != base.quads.size())
    throw InputError("asset base mesh has " + std::to_string(base.quads.size()) + " quads but " +
                     std::to_string(base.quadSquare.size()) + " quad-to-square entries");
  for (std::size_t q = 0; q < base.quads.size(); ++q)
    for (uint32_t v : base.quads[q])
      if (v >= base.positions.size())
        throw InputError("asset base quad " + std::to_string(q) + " refers to vertex " + std::to_string(v) +
                         " of " + std::to_string(base.positions.size()));
  for (std::size_t v = 0; v < base.positions.size(); ++v) {
    const glm::vec3& p = base.positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError("asset base vertex " + std::to_string(v) + " has a non-finite position");
  }
}

// Newell's normal: well defined for non-planar quads, and for one that degenerates into a
// triangle.
glm::vec3 quadNormal(const std::array<glm::vec3, 4>& p) {
  glm::vec3 n(0.0f);
  for (int i = 0; i < 4; ++i) {
    const glm::vec3& a = p[static_cast<std::size_t>(i)];
    const glm::vec3& b = p[static_cast<std::size_t>((i + 1) % 4)];
    n += glm::vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  float length = glm::length(n);
  return length > 0.0f ? n / length : glm::vec3(0.0f, 1.0f, 0.0f);
}

}  // namespace

DrawMesh buildDrawMesh(const Asset& asset) {
  const AssetBaseMesh& base = asset.base;
  validate(base);

  DrawMesh mesh;
  mesh.triangles.reserve(base.quads.size() * 6);
  // On a closed manifold quad mesh a vertex's valence is the number of quads around it.
  std::vector<uint32_t> valence(base.positions.size(), 0);
  for (const auto& quad : base.quads)
    for (uint32_t v : quad) ++valence[v];
  std::unordered_set<uint64_t> seenEdges;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (std::size_t q = 0; q < base.quads.size(); ++q) {
    const auto& quad = base.quads[q];
    std::array<glm::vec3, 4> p;
    for (std::size_t i = 0; i < 4; ++i) {
      p[i] = base.positions[quad[i]];
      lo = glm::min(lo, p[i]);
      hi = glm::max(hi, p[i]);
    }
    glm::vec3 n = quadNormal(p);
    uint32_t irregular = 0;
    for (uint32_t v : quad) irregular += valence[v] != 4 ? 1u : 0u;
    for (std::size_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.triangles.push_back({p[i], n, base.quadSquare[q], irregular});
    for (std::size_t i = 0; i < 4; ++i) {
      uint32_t a = quad[i], b = quad[(i + 1) % 4];
      uint64_t key = (uint64_t{std::min(a, b)} << 32) | std::max(a, b);
      if (seenEdges.insert(key).second) {
        mesh.edges.push_back(base.positions[a]);
        mesh.edges.push_back(base.positions[b]);
      }
    }
  }
  mesh.center = 0.5f * (lo + hi);
  for (const SurfaceVertex& v : mesh.triangles)
    mesh.radius = std::max(mesh.radius, glm::length(v.position - mesh.center));
  // A single point still needs a non-zero sphere to place the camera.
  if (!(mesh.radius > 0.0f)) mesh.radius = 1.0f;
  return mesh;
}

}  // namespace cubist::runtime
