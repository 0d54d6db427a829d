#pragma once
// Internal to the segmentation: the cut graph that strokes and kept paths draw on M and P.
#include <cstdint>
#include <vector>

#include "cubist/baker/segmentation/segmentation.h"
#include "cubist/baker/common/surface_graph.h"

namespace cubist::detail {

// An edge of the cut graph: a stroke segment or a kept path between two samples, drawn on
// both surfaces as vertex paths from sample `from` to sample `to`.
struct CutEdge {
  uint32_t from, to;
  std::vector<uint32_t> meshPath, polycubePath;
  int stroke = -1;  // the stroke it belongs to, or -1 for a shortest path
};

// One surface with the cuts drawn so far.
class CutSurface {
public:
  CutSurface(const TriangleMesh& surface, std::vector<uint32_t> sampleVertex);

  const TriangleMesh& surface() const { return *surface_; }
  const SurfaceGraph& graph() const { return graph_; }
  const std::vector<uint32_t>& sampleVertex() const { return sampleVertex_; }
  uint32_t sampleAt(uint32_t vertex) const { return sampleOfVertex_[vertex]; }
  bool occupied(uint32_t vertex) const { return occupant_[vertex] != kNone; }
  uint32_t cutEdgeOn(uint32_t meshEdge) const { return cutOfEdge_[meshEdge]; }

  // Whether `path` (from one sample to another) could be drawn: it enters no occupied
  // vertex except its ends and runs along no edge that is already cut.
  bool isFree(const std::vector<uint32_t>& path) const;
  void draw(uint32_t cutEdge, const std::vector<uint32_t>& path);

  // The cut edges leaving sample `s`, in counter-clockwise order around its vertex.
  // Each entry is 2*edge + (0 if the edge starts at s, 1 if it ends there).
  std::vector<uint32_t> rotationAt(uint32_t s, const std::vector<CutEdge>& edges,
                                   bool meshSide) const;

private:
  std::vector<uint32_t> ringAround(uint32_t vertex) const;

  const TriangleMesh* surface_;
  SurfaceGraph graph_;
  std::vector<uint32_t> sampleVertex_, sampleOfVertex_, occupant_, cutOfEdge_;
  std::vector<uint32_t> triangleOffsets_, vertexTriangles_;
};

// Per vertex: the key of the region the stroke edges cut it into (the same key for the same
// region on M and on P; kNone for a region no stroke bounds); kOnStroke for stroke vertices.
inline constexpr uint32_t kOnStroke = kNone - 1;
std::vector<uint32_t> strokeRegionKeys(const TriangleMesh& surface, const std::vector<CutEdge>& strokeEdges,
                                       bool meshSide);

// Same cyclic sequence up to rotation.
bool sameCycle(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b);

// Cuts `side` along every edge's path and returns its patches (patches[k].triangles etc.).
std::vector<Patch> extractPatches(const CutSurface& side, std::vector<uint32_t>& trianglePatch);

}  // namespace cubist::detail
