#pragma once
// A triangle mesh's edges as a graph: undirected edges with their triangles, vertex
// adjacency in compressed rows, and Dijkstra over it (single- and multi-source). The
// segmentation's Voronoi regions and cut paths, and the stroke paths, all run on this.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <unordered_map>
#include <vector>

#include "cubist/engine/mesh.h"

namespace cubist {

inline constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

class SurfaceGraph {
public:
  explicit SurfaceGraph(const TriangleMesh& mesh);

  std::size_t vertexCount() const { return offsets_.size() - 1; }
  std::size_t edgeCount() const { return edges_.size(); }

  // Edge e joins edges()[e][0] < edges()[e][1]; its triangles (kNone on a boundary).
  const std::vector<std::array<uint32_t, 2>>& edges() const { return edges_; }
  const std::array<uint32_t, 2>& edgeTriangles(uint32_t e) const { return edgeTriangles_[e]; }
  // The edge opposite corner c of triangle t, i.e. from corner c+1 to corner c+2.
  uint32_t triangleEdge(uint32_t t, int c) const { return triangleEdges_[t][c]; }
  uint32_t findEdge(uint32_t a, uint32_t b) const;  // kNone if a and b are not adjacent
  double edgeLength(uint32_t e) const { return lengths_[e]; }

  // Neighbours of v and the edges leading to them, as index ranges into the two arrays.
  std::size_t firstNeighbour(uint32_t v) const { return offsets_[v]; }
  std::size_t endNeighbour(uint32_t v) const { return offsets_[v + 1]; }
  uint32_t neighbour(std::size_t slot) const { return neighbours_[slot]; }
  uint32_t neighbourEdge(std::size_t slot) const { return neighbourEdges_[slot]; }

private:
  std::vector<std::array<uint32_t, 2>> edges_;
  std::vector<std::array<uint32_t, 2>> edgeTriangles_;
  std::vector<std::array<uint32_t, 3>> triangleEdges_;
  std::vector<double> lengths_;
  std::vector<uint32_t> offsets_, neighbours_, neighbourEdges_;
  std::unordered_map<uint64_t, uint32_t> edgeOfPair_;
};

struct ShortestPaths {
  std::vector<double> distance;  // infinity where unreachable
  std::vector<uint32_t> parent;  // previous vertex on a shortest path, kNone at sources
  std::vector<uint32_t> source;  // index into the sources list of the nearest source
};

// Vertices for which `blocked` is true are never entered (sources always are).
using VertexFilter = std::function<bool(uint32_t)>;

// With `stopAt`, the search ends once that vertex's distance is final.
ShortestPaths multiSourceDijkstra(const SurfaceGraph& graph, const std::vector<uint32_t>& sources,
                                  const VertexFilter& blocked = {}, uint32_t stopAt = kNone);

// The vertices of a shortest path from `from` to `to`, both included; empty if none exists.
std::vector<uint32_t> shortestPath(const SurfaceGraph& graph, uint32_t from, uint32_t to,
                                   const VertexFilter& blocked = {});

}  // namespace cubist
