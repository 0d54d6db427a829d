#pragma once
// Steps 3-6 of the bake as one call: segmentation, patch maps, global smoothing, metrics.
#include <filesystem>
#include <optional>

#include "cubist/baker/polycube_map.h"
#include "cubist/baker/segmentation.h"
#include "cubist/baker/stage_timer.h"
#include "cubist/baker/strokes.h"
#include "cubist/engine/polycube.h"

namespace cubist {

struct PolycubeMapOptions {
  int levels = 5;  // S_n: each base quad becomes a 2^n x 2^n grid
  SegmentationOptions segmentation;
  SmoothingOptions smoothing;
  bool smooth = true;
  // Pair P's lattice vertices with their nearest mesh points as extra samples (where they
  // agree with the strokes). Without strokes they are the only correspondences and always
  // used; with strokes they are off by default: on coarse meshes the many small patches they
  // make measured worse (bunny-small, level 5: area distortion 11.7 against 1.76 without).
  bool latticeSamples = false;
  std::optional<std::filesystem::path> debugDir;  // segmentations (PLY) and S_n (OBJ) go here
};

struct PolycubeMapResult {
  Segmentation segmentation;  // refers to the SnappedStrokes' surfaces
  GridSurface grid;
  MapSamples map;
  PatchMapStats patchMaps;
  SmoothingResult smoothing;
  MapMetrics metrics;
  bool defaultCorrespondences = false;  // no strokes: samples at the polycube's lattice vertices
  std::size_t samples = 0;
};

// `snapped` holds M and the refined P with the strokes on them (possibly none). Throws
// InputError when the strokes do not cut M and P alike, after writing the two segmentations
// to options.debugDir when one is given.
// `timer`, when given, records the sub-stages.
PolycubeMapResult buildPolycubeMap(const SnappedStrokes& snapped, const Polycube& polycube,
                                   const PolycubeSurface& surface, const PolycubeMapOptions& options,
                                   const std::string& strokesName, StageTimer* timer = nullptr);

// Default correspondences for a bake without strokes: each vertex of P's base surface paired
// with the mesh vertex nearest to it.
std::vector<PointSample> latticeVertexSamples(const PolycubeSurface& surface, const TriangleMesh& refinedPolycube,
                                              const TriangleMesh& mesh);

}  // namespace cubist
