#include "cubist/baker/segmentation/segmentation_graph.h"

#include <algorithm>

#include "cubist/engine/error.h"

namespace cubist::detail {

CutSurface::CutSurface(const TriangleMesh& surface, std::vector<uint32_t> sampleVertex)
    : surface_(&surface), graph_(surface), sampleVertex_(std::move(sampleVertex)) {
  const std::size_t n = surface.positions.size();
  sampleOfVertex_.assign(n, kNone);
  occupant_.assign(n, kNone);
  cutOfEdge_.assign(graph_.edgeCount(), kNone);
  for (uint32_t s = 0; s < sampleVertex_.size(); ++s) {
    sampleOfVertex_[sampleVertex_[s]] = s;
    occupant_[sampleVertex_[s]] = kNone - 1;  // samples are never crossed by a path
  }
  triangleOffsets_.assign(n + 1, 0);
  for (const auto& t : surface.triangles)
    for (uint32_t v : t) ++triangleOffsets_[v + 1];
  for (std::size_t v = 0; v < n; ++v) triangleOffsets_[v + 1] += triangleOffsets_[v];
  vertexTriangles_.resize(triangleOffsets_[n]);
  std::vector<uint32_t> fill(triangleOffsets_.begin(), triangleOffsets_.end() - 1);
  for (uint32_t t = 0; t < surface.triangles.size(); ++t)
    for (uint32_t v : surface.triangles[t]) vertexTriangles_[fill[v]++] = t;
}

bool CutSurface::isFree(const std::vector<uint32_t>& path) const {
  if (path.size() < 2) return false;
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    if (occupied(path[i])) return false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const uint32_t e = graph_.findEdge(path[i], path[i + 1]);
    if (e == kNone || cutOfEdge_[e] != kNone) return false;
  }
  return true;
}

void CutSurface::draw(uint32_t cutEdge, const std::vector<uint32_t>& path) {
  CUBIST_ASSERT(isFree(path), "only free paths are drawn");
  for (std::size_t i = 1; i + 1 < path.size(); ++i) occupant_[path[i]] = cutEdge;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    cutOfEdge_[graph_.findEdge(path[i], path[i + 1])] = cutEdge;
}

std::vector<uint32_t> CutSurface::ringAround(uint32_t vertex) const {
  // In a counter-clockwise triangle (v, a, b), b follows a counter-clockwise around v.
  std::vector<std::pair<uint32_t, uint32_t>> next;
  for (uint32_t slot = triangleOffsets_[vertex]; slot < triangleOffsets_[vertex + 1]; ++slot) {
    const auto& t = surface_->triangles[vertexTriangles_[slot]];
    const int c = t[0] == vertex ? 0 : (t[1] == vertex ? 1 : 2);
    next.emplace_back(t[(c + 1) % 3], t[(c + 2) % 3]);
  }
  std::vector<uint32_t> ring;
  if (next.empty()) return ring;
  uint32_t current = next.front().first;
  for (std::size_t step = 0; step < next.size(); ++step) {
    ring.push_back(current);
    const auto it = std::find_if(next.begin(), next.end(),
                                 [&](const auto& edge) { return edge.first == current; });
    CUBIST_ASSERT(it != next.end(), "closed manifold surface: every ring is a cycle");
    current = it->second;
  }
  return ring;
}

std::vector<uint32_t> CutSurface::rotationAt(uint32_t s, const std::vector<CutEdge>& edges,
                                             bool meshSide) const {
  const uint32_t v = sampleVertex_[s];
  const std::vector<uint32_t> ring = ringAround(v);
  std::vector<std::pair<std::size_t, uint32_t>> leaving;  // (ring position, entry)
  for (uint32_t e = 0; e < edges.size(); ++e) {
    const auto& path = meshSide ? edges[e].meshPath : edges[e].polycubePath;
    for (int end = 0; end < 2; ++end) {
      if ((end == 0 ? edges[e].from : edges[e].to) != s) continue;
      const uint32_t step = end == 0 ? path[1] : path[path.size() - 2];
      const auto at = std::find(ring.begin(), ring.end(), step);
      CUBIST_ASSERT(at != ring.end(), "a path leaves a sample through a neighbour");
      leaving.emplace_back(std::size_t(at - ring.begin()), 2 * e + uint32_t(end));
    }
  }
  std::sort(leaving.begin(), leaving.end());
  std::vector<uint32_t> rotation;
  for (const auto& [position, entry] : leaving) rotation.push_back(entry);
  return rotation;
}

bool sameCycle(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  if (a.size() != b.size()) return false;
  if (a.empty()) return true;
  for (std::size_t shift = 0; shift < b.size(); ++shift) {
    if (b[shift] != a[0]) continue;
    bool equal = true;
    for (std::size_t i = 0; i < a.size() && equal; ++i) equal = a[i] == b[(i + shift) % b.size()];
    if (equal) return true;
  }
  return false;
}

}  // namespace cubist::detail
