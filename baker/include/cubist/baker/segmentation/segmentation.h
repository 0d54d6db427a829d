#pragma once
// Segmentation of M and P into matching disc patches (paper 3.2.2-3.2.3).
//
// Strokes are sampled (m = floor(L / l) + 2 samples each, matched by relative arc length);
// a multi-source Dijkstra from the samples gives their Voronoi regions on M, and samples whose
// regions touch are joined by shortest paths on M and on P. A path is kept only if it crosses
// no stroke and no kept path on either surface and enters its two samples in the same cyclic
// order on both (so the two cut graphs stay the same embedded graph). Cuts run along mesh
// edges: stroke paths and shortest paths are vertex paths. The patches are what is left
// between the cuts, each re-indexed as its own mesh (a vertex on a cut gets one copy per side).
#include <cstdint>
#include <string>
#include <vector>

#include "cubist/engine/mesh.h"

namespace cubist {

// One stroke pair as vertex paths on M and on P (consecutive vertices share a mesh edge).
struct StrokePaths {
  std::string name;
  bool closed = false;
  std::vector<uint32_t> meshPath, polycubePath;
};

struct SegmentationOptions {
  // The stroke spacing l is the shortest distance between two strokes, clamped to this range
  // (fractions of M's bounding-box diagonal): the lower bound keeps nearly touching strokes
  // from producing thousands of samples, the upper bound keeps samples dense enough to cut
  // the surface into discs when there are only a few strokes.
  double minSampleSpacing = 0.03;
  double maxSampleSpacing = 0.12;
};

struct SurfaceSide {
  const TriangleMesh* surface = nullptr;
  std::vector<uint32_t> sampleVertex;  // per sample
};

// A patch of one surface as a disc mesh of its own.
struct Patch {
  std::vector<uint32_t> vertexOrigin;             // patch vertex -> surface vertex
  std::vector<std::array<uint32_t, 3>> triangles;  // over patch vertices
  std::vector<uint32_t> triangleOrigin;           // patch triangle -> surface triangle
  std::vector<uint32_t> boundary;                 // the loop, patch on its left
  std::vector<std::size_t> anchorIndices;         // positions in `boundary` that are samples
  std::vector<uint32_t> anchorSamples;            // the sample at each of those positions
  std::vector<uint32_t> boundaryCutEdges;         // per anchor: the cut edge leaving it along the loop
  std::vector<uint32_t> allCutEdges;              // every cut edge on any boundary loop (sorted)
  int boundaryLoops = 0;
  int eulerCharacteristic = 0;
  bool isDisc() const { return boundaryLoops == 1 && eulerCharacteristic == 1; }
};

struct Segmentation {
  SurfaceSide mesh, polycube;
  std::vector<std::string> sampleStroke;  // name of a stroke each sample lies on
  std::size_t strokeSegments = 0, pathsKept = 0, pathsRejected = 0;
  std::size_t pointSamplesOffered = 0, pointSamplesKept = 0;
  std::size_t piecesJoined = 0;  // extra paths that joined separate pieces of the cut graph
  std::vector<Patch> meshPatches, polycubePatches;  // paired by index when consistent
  std::vector<uint32_t> meshTrianglePatch, polycubeTrianglePatch;  // indices before pairing
  // Empty when the two segmentations match; otherwise one line naming the strokes around the
  // first region that differs and how (the caller writes debug files, then reports it).
  std::string inconsistency;
};

// Throws InputError for strokes that cannot be drawn (overlapping, or meeting on one surface
// only); differences between the segmentations are returned in `inconsistency`.
// `pointSamples` are extra corresponding (mesh vertex, polycube vertex) samples that lie on
// no stroke (the polycube's lattice vertices paired with their nearest mesh points). They
// fill in the regions far from strokes; one is dropped when it lies in a different stroke
// region on M than on P, or within half the sample spacing of a stroke or another sample.
// For each of M's patches, P's patch it pairs with by the test segment() applies (both discs,
// bounded by the same cycle of samples and cut edges), or UINT32_MAX: where the segmentations
// differ, the patches that already match (the editor colours those, the rest grey, as the
// paper's Fig. 5). With no inconsistency every patch pairs with its own index.
std::vector<uint32_t> matchingPolycubePatches(const Segmentation& segmentation);

struct PointSample {
  uint32_t meshVertex, polycubeVertex;
  std::string name;
};
Segmentation segment(const TriangleMesh& mesh, const TriangleMesh& polycube,
                     const std::vector<StrokePaths>& strokes,
                     const std::vector<PointSample>& pointSamples = {},
                     const SegmentationOptions& options = {});

}  // namespace cubist
