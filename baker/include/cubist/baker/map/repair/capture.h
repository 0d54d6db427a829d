#pragma once
// Capturing the points of M that phi's image passes by (beyond the paper).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/engine/mesh.h"

namespace cubist {

// Points of M that phi's image passes by (beyond the paper): tips of spikes, claws and sharp
// corners, which a few stretched grid quads span as chords. Each of M's distance samples (its
// vertices and triangle centroids, as the Hausdorff distance takes them) farther than
// `threshold` (of M's bounding-box diagonal) from the image, farthest first, takes the nearest
// corner of the image quad nearest to it (no two captured corners neighbours), and `rings`
// rings around that corner follow it by projected uniform-Laplacian steps; a capture that
// leaves more than `foldAllowance` more flipped or nearly degenerate triangles there than
// before is undone (an allowance, for the untangling undoes a few: a stricter test refuses
// the largest gaps, which most need capturing). `passes` times, each measuring again. The
// captured corners are then held by the untangling. Where more than `maxUncoveredShare` of
// the samples are far, a part of M is missing from the polycube (a limb thinner than its
// cells) rather than a tip passed by, and nothing is captured (captures pulling the grid
// toward a missing part leave folds).
struct CaptureOptions {
  double threshold = 0.003;
  int passes = 3;
  int rings = 4;
  int steps = 40;
  double step = 0.5;
  double maxAngleDistortion = 1000.0;  // a triangle more distorted than this counts as degenerate
  std::size_t foldAllowance = 8;
  double maxUncoveredShare = 0.05;
  // Samples no grid vertex is within the threshold of are measured against every image quad
  // when there are at most this many, else with a BVH over the image (the same distances).
  std::size_t fewSamples = 64;
  // The other way, S_n -> M: a centroid or edge midpoint of an image quad farther than this
  // from M pulls the quad's nearest corner not held onto M's point nearest to it (quads
  // stretched over the gaps between claws or fingers).
  // Higher than `threshold`, for those quads are long: a lower one pulls so many corners
  // that folds are left.
  // 0 measures nothing.
  double imageThreshold = 0.005;
};
struct CaptureResult {
  std::size_t uncovered = 0;  // samples farther than the threshold before the first pass
  std::size_t captured = 0, refused = 0, released = 0;
  std::size_t capturedImage = 0;  // of `captured`, those pulled by the image's samples
  bool skipped = false;  // too many far samples (maxUncoveredShare)
  std::vector<uint8_t> held;  // per grid vertex: captured (and not released)
};
CaptureResult captureUncoveredPoints(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                     const CaptureOptions& options = {});
// Lets go of the captured corners of flipped triangles (clears them in `held`); how many.
std::size_t releaseFoldedCaptures(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                  std::vector<uint8_t>& held);

// The untangling after a capture: its corners held through the vertex moves and Laplacian
// rounds, those then left on a fold let go (capture.released), and the whole untangling run
// again; the plain untangling where nothing was captured.
UntangleResult untangleHoldingCaptures(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                       const UntangleOptions& options, CaptureResult& capture);

}  // namespace cubist
