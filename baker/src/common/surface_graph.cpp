#include "cubist/baker/common/surface_graph.h"

#include <algorithm>
#include <queue>

#include <glm/geometric.hpp>

#include "cubist/engine/error.h"
#include "cubist/baker/common/edge_key.h"

namespace cubist {
namespace {


}  // namespace

SurfaceGraph::SurfaceGraph(const TriangleMesh& mesh) {
  const std::size_t n = mesh.positions.size();
  edgeOfPair_.reserve(mesh.triangles.size() * 2);
  triangleEdges_.resize(mesh.triangles.size());
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = mesh.triangles[t][(c + 1) % 3], b = mesh.triangles[t][(c + 2) % 3];
      auto [it, inserted] = edgeOfPair_.try_emplace(detail::undirectedEdgeKey(a, b), uint32_t(edges_.size()));
      if (inserted) {
        edges_.push_back({std::min(a, b), std::max(a, b)});
        edgeTriangles_.push_back({t, kNone});
        lengths_.push_back(glm::length(mesh.positions[a] - mesh.positions[b]));
      } else {
        CUBIST_ASSERT(edgeTriangles_[it->second][1] == kNone, "edge-manifold mesh");
        edgeTriangles_[it->second][1] = t;
      }
      triangleEdges_[t][c] = it->second;
    }
  }

  offsets_.assign(n + 1, 0);
  for (const auto& e : edges_) {
    ++offsets_[e[0] + 1];
    ++offsets_[e[1] + 1];
  }
  for (std::size_t v = 0; v < n; ++v) offsets_[v + 1] += offsets_[v];
  neighbours_.resize(offsets_[n]);
  neighbourEdges_.resize(offsets_[n]);
  std::vector<uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (uint32_t e = 0; e < edges_.size(); ++e) {
    const auto [a, b] = edges_[e];
    neighbours_[fill[a]] = b;
    neighbourEdges_[fill[a]++] = e;
    neighbours_[fill[b]] = a;
    neighbourEdges_[fill[b]++] = e;
  }
}

uint32_t SurfaceGraph::findEdge(uint32_t a, uint32_t b) const {
  const auto it = edgeOfPair_.find(detail::undirectedEdgeKey(a, b));
  return it == edgeOfPair_.end() ? kNone : it->second;
}

ShortestPaths multiSourceDijkstra(const SurfaceGraph& graph, const std::vector<uint32_t>& sources,
                                  const VertexFilter& blocked, uint32_t stopAt) {
  const std::size_t n = graph.vertexCount();
  ShortestPaths result{std::vector<double>(n, std::numeric_limits<double>::infinity()),
                       std::vector<uint32_t>(n, kNone), std::vector<uint32_t>(n, kNone)};
  using Entry = std::pair<double, uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (uint32_t s = 0; s < sources.size(); ++s) {
    result.distance[sources[s]] = 0.0;
    result.source[sources[s]] = s;
    queue.push({0.0, sources[s]});
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > result.distance[v]) continue;
    if (v == stopAt) break;
    for (std::size_t slot = graph.firstNeighbour(v); slot < graph.endNeighbour(v); ++slot) {
      const uint32_t w = graph.neighbour(slot);
      const double candidate = d + graph.edgeLength(graph.neighbourEdge(slot));
      if (candidate >= result.distance[w] || (blocked && blocked(w))) continue;
      result.distance[w] = candidate;
      result.parent[w] = v;
      result.source[w] = result.source[v];
      queue.push({candidate, w});
    }
  }
  return result;
}

std::vector<uint32_t> shortestPath(const SurfaceGraph& graph, uint32_t from, uint32_t to,
                                   const VertexFilter& blocked) {
  // Let the target in even when the filter blocks it: paths end on strokes and samples.
  const VertexFilter filter = [&](uint32_t v) { return v != to && blocked && blocked(v); };
  const ShortestPaths paths = multiSourceDijkstra(graph, {from}, filter, to);
  if (paths.parent[to] == kNone && to != from) return {};
  std::vector<uint32_t> path;
  for (uint32_t v = to; v != kNone; v = paths.parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace cubist
