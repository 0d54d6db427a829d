#pragma once
// Checks of a triangle mesh's topology and measures, shared by the tests of the baker's inputs.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "cubist/baker/input/hole_filling.h"
#include "cubist/engine/mesh.h"

namespace cubist::test {

inline double signedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume += glm::dot(mesh.positions[t[0]], glm::cross(mesh.positions[t[1]], mesh.positions[t[2]])) / 6.0;
  return volume;
}

// Every undirected edge has exactly two faces that run it in opposite directions.
inline void expectClosedOriented(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "directed edge " << edge.first << "->" << edge.second << " used twice";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "edge " << edge.first << "-" << edge.second << " is open";
  }
  EXPECT_TRUE(findBoundaryLoops(mesh.triangles).empty());
}

// Closed and oriented, and vertex-manifold: the link of every vertex is one cycle through all
// its triangles.
inline void expectClosedManifold(const TriangleMesh& mesh) {
  expectClosedOriented(mesh);
  std::vector<std::map<uint32_t, uint32_t>> link(mesh.positions.size());
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) link[t[c]][t[(c + 1) % 3]] = t[(c + 2) % 3];
  for (uint32_t v = 0; v < link.size(); ++v) {
    ASSERT_FALSE(link[v].empty()) << "vertex " << v << " is unused";
    std::size_t steps = 0;
    uint32_t x = link[v].begin()->first;
    do {
      x = link[v].at(x);
      ++steps;
    } while (x != link[v].begin()->first && steps <= link[v].size());
    EXPECT_EQ(steps, link[v].size()) << "vertex " << v << " has several fans";
  }
}

}  // namespace cubist::test
