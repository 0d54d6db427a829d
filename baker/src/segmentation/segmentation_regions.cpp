// The regions that the strokes alone cut a surface into, named so that M and P agree: a
// region's key is the smallest (stroke segment, side) on its boundary. Extra samples are
// kept only where a point's region on M is the same as its partner's on P, so they can
// never sit on opposite sides of a stroke.
#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "cubist/baker/segmentation/segmentation_graph.h"
#include "cubist/baker/common/edge_key.h"
#include "cubist/baker/common/union_find.h"

namespace cubist::detail {

// Stroke keys are small; with no strokes every region key is kNone, so on-stroke vertices
// need a mark of their own.

std::vector<uint32_t> strokeRegionKeys(const TriangleMesh& surface, const std::vector<CutEdge>& strokeEdges,
                                       bool meshSide) {
  const std::size_t triangleCount = surface.triangles.size();
  // Directed stroke edge (a -> b) -> key of the side to its left.
  std::unordered_map<uint64_t, uint32_t> leftKey;
  for (uint32_t e = 0; e < strokeEdges.size(); ++e) {
    const auto& path = meshSide ? strokeEdges[e].meshPath : strokeEdges[e].polycubePath;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      leftKey[detail::directedEdgeKey(path[i], path[i + 1])] = 2 * e;
      leftKey[detail::directedEdgeKey(path[i + 1], path[i])] = 2 * e + 1;
    }
  }

  detail::UnionFind pieces(triangleCount);
  const auto find = [&](uint32_t x) { return pieces.find(x); };
  std::unordered_map<uint64_t, uint32_t> triangleOfDirected;
  triangleOfDirected.reserve(3 * triangleCount);
  for (uint32_t t = 0; t < triangleCount; ++t)
    for (int c = 0; c < 3; ++c)
      triangleOfDirected[detail::directedEdgeKey(surface.triangles[t][c], surface.triangles[t][(c + 1) % 3])] = t;
  std::vector<uint32_t> regionKey(triangleCount, kNone);
  for (uint32_t t = 0; t < triangleCount; ++t)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = surface.triangles[t][c], b = surface.triangles[t][(c + 1) % 3];
      if (const auto cut = leftKey.find(detail::directedEdgeKey(a, b)); cut != leftKey.end()) {
        regionKey[t] = std::min(regionKey[t], cut->second);
        continue;
      }
      const auto other = triangleOfDirected.find(detail::directedEdgeKey(b, a));
      if (other != triangleOfDirected.end()) pieces.unite(t, other->second);
    }
  std::unordered_map<uint32_t, uint32_t> keyOfRoot;
  for (uint32_t t = 0; t < triangleCount; ++t) {
    auto [it, inserted] = keyOfRoot.try_emplace(find(t), regionKey[t]);
    if (!inserted) it->second = std::min(it->second, regionKey[t]);
  }

  std::vector<uint32_t> vertexKey(surface.positions.size(), kOnStroke);
  std::vector<bool> onStroke(surface.positions.size(), false);
  for (const CutEdge& e : strokeEdges)
    for (uint32_t v : meshSide ? e.meshPath : e.polycubePath) onStroke[v] = true;
  for (uint32_t t = 0; t < triangleCount; ++t)
    for (uint32_t v : surface.triangles[t])
      if (!onStroke[v]) vertexKey[v] = keyOfRoot[find(t)];
  return vertexKey;
}

}  // namespace cubist::detail
