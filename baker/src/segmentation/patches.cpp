// Cutting a surface along the cut graph and re-indexing each patch as a mesh of its own.
#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "cubist/engine/error.h"
#include "cubist/baker/segmentation/segmentation_graph.h"
#include "cubist/baker/common/union_find.h"

namespace cubist::detail {
namespace {

int cornerOf(const std::array<uint32_t, 3>& t, uint32_t v) {
  return t[0] == v ? 0 : (t[1] == v ? 1 : 2);
}

// Walks the boundary edges (patch on the left) into loops; returns the first, counts all.
std::vector<uint32_t> boundaryLoop(const std::unordered_map<uint32_t, uint32_t>& next, int& loops) {
  std::unordered_map<uint32_t, bool> visited;
  std::vector<uint32_t> first;
  loops = 0;
  for (const auto& [start, unused] : next) {
    if (visited[start]) continue;
    ++loops;
    std::vector<uint32_t> loop;
    uint32_t v = start;
    while (!visited[v]) {
      visited[v] = true;
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) break;
      v = it->second;
    }
    if (first.empty()) first = std::move(loop);
  }
  return first;
}

}  // namespace

std::vector<Patch> extractPatches(const CutSurface& side, std::vector<uint32_t>& trianglePatch) {
  const TriangleMesh& surface = side.surface();
  const SurfaceGraph& graph = side.graph();
  const std::size_t triangleCount = surface.triangles.size();

  UnionFind triangles(triangleCount), corners(3 * triangleCount);
  for (uint32_t e = 0; e < graph.edgeCount(); ++e) {
    const auto [t1, t2] = graph.edgeTriangles(e);
    if (side.cutEdgeOn(e) != kNone || t2 == kNone) continue;
    triangles.unite(t1, t2);
    for (uint32_t v : graph.edges()[e])
      corners.unite(3 * t1 + uint32_t(cornerOf(surface.triangles[t1], v)),
                    3 * t2 + uint32_t(cornerOf(surface.triangles[t2], v)));
  }

  std::unordered_map<uint32_t, uint32_t> patchOfRoot;
  trianglePatch.assign(triangleCount, kNone);
  std::vector<Patch> patches;
  std::vector<std::unordered_map<uint32_t, uint32_t>> vertexOfCorner;
  for (uint32_t t = 0; t < triangleCount; ++t) {
    auto [it, inserted] = patchOfRoot.try_emplace(triangles.find(t), uint32_t(patches.size()));
    if (inserted) {
      patches.emplace_back();
      vertexOfCorner.emplace_back();
    }
    const uint32_t k = it->second;
    trianglePatch[t] = k;
    Patch& patch = patches[k];
    std::array<uint32_t, 3> local;
    for (int c = 0; c < 3; ++c) {
      auto [slot, added] =
          vertexOfCorner[k].try_emplace(corners.find(3 * t + uint32_t(c)), uint32_t(patch.vertexOrigin.size()));
      if (added) patch.vertexOrigin.push_back(surface.triangles[t][c]);
      local[c] = slot->second;
    }
    patch.triangles.push_back(local);
    patch.triangleOrigin.push_back(t);
  }

  for (Patch& patch : patches) {
    std::unordered_map<uint32_t, uint32_t> next, cutAlong;  // boundary: from -> to, cut entry
    std::size_t boundaryEdges = 0;
    for (std::size_t i = 0; i < patch.triangles.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        const uint32_t e = graph.triangleEdge(patch.triangleOrigin[i], c);
        if (side.cutEdgeOn(e) == kNone) continue;
        ++boundaryEdges;
        const uint32_t from = patch.triangles[i][(c + 1) % 3];
        next[from] = patch.triangles[i][(c + 2) % 3];
        cutAlong[from] = side.cutEdgeOn(e);
      }
    }
    const std::size_t edges = (3 * patch.triangles.size() + boundaryEdges) / 2;
    patch.eulerCharacteristic =
        int(patch.vertexOrigin.size()) - int(edges) + int(patch.triangles.size());
    patch.boundary = boundaryLoop(next, patch.boundaryLoops);
    for (const auto& [from, cut] : cutAlong) patch.allCutEdges.push_back(cut);
    std::sort(patch.allCutEdges.begin(), patch.allCutEdges.end());
    patch.allCutEdges.erase(std::unique(patch.allCutEdges.begin(), patch.allCutEdges.end()), patch.allCutEdges.end());
    for (std::size_t i = 0; i < patch.boundary.size(); ++i) {
      const uint32_t sample = side.sampleAt(patch.vertexOrigin[patch.boundary[i]]);
      if (sample == kNone) continue;
      patch.anchorIndices.push_back(i);
      patch.anchorSamples.push_back(sample);
      patch.boundaryCutEdges.push_back(cutAlong.at(patch.boundary[i]));
    }
  }
  return patches;
}

}  // namespace cubist::detail
