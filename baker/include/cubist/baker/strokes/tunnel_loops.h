#pragma once
// Tunnel loops for meshes of genus g > 0 (paper 3.2.1, docs/design/pipeline.md step 2).
//
// Two control points give a harmonic field f on each surface (cotangent Laplacian, f = 0 at
// the first point and 1 at the second). Its level sets are cut at K levels; each level is a
// set of closed contours, and the pieces of surface between two consecutive levels join the
// contours below to those above. That graph (contours and pieces) is a sampled Reeb graph of
// f: it has g independent cycles, one per handle, when the levels are fine enough that no
// piece holds a whole handle (K doubles until it does). Cutting the surface along a contour
// that lies on a cycle keeps it connected and removes one handle; after g such cuts the
// surface is genus 0 with 2g holes, and the g contours become closed strokes.
//
// Which contour: a cycle's branches are chains of contours between two saddles. On P the
// chain with the shortest contour is cut first (ties broken by its centroid's x, then y,
// then z), at the contour halfway along the chain, i.e. between the split and the merge
// saddle. On M each P loop picks, among the chains still on a cycle of M's graph, the one
// with a contour nearest to it in position once P's bounding box is laid onto M's (centroid
// and radius); so a loop is matched through the structure of both graphs and the loops'
// places, never through the order of their field values, which is arbitrary for tunnels
// side by side across the field (a 2 x 2 grid of holes, a ring of holes). The match is then
// checked: every M loop must be nearer to its own P loop than to any other, and the other
// way round (docs/design/tunnels.md).
//
// Limits: the contours are level sets, so they follow the geometry only as well as f does;
// a loop is as long as the handle's cross-section where f crosses it (on a thick bar this is
// the bar's girth, not the shortest loop around it). P may be moved and scaled against M (its
// box is laid onto M's) but not turned, as the lattice samples already assume.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/baker/strokes/strokes.h"
#include "cubist/engine/mesh.h"

namespace cubist {
class SurfaceGraph;
}

namespace cubist {

// f on every vertex of a closed mesh with f(source) = 0 and f(sink) = 1, harmonic elsewhere
// under the cotangent Laplacian (Eigen SimplicialLDLT: the cotangent stiffness matrix is
// positive semi-definite even where weights are negative, and definite once f is fixed at
// two vertices of a connected mesh). Asserts source != sink.
std::vector<double> harmonicField(const TriangleMesh& mesh, uint32_t source, uint32_t sink);

// One closed level-set contour of f, oriented with higher f on its left (seen from outside).
struct LevelContour {
  double level = 0.0;
  double length = 0.0;
  glm::dvec3 centroid{0.0};  // length-weighted
  std::vector<glm::dvec3> points;  // the crossings of mesh edges, in order; closed
};

struct TunnelLoopOptions {
  int initialLevels = 128;  // K, doubled until the graph shows every handle
  int maxLevels = 4096;
  int pointsPerLoop = 32;   // the loop is resampled to this many points by arc length
  // Whether a user placed the control points (strokes.json) or a zero-input bake did: the
  // errors tell a user to move their points, and never ask that of points nobody gave.
  bool controlPointsGiven = true;
};

// P's bounding box laid onto M's, axis by axis: where P's loops are compared with M's.
struct LoopAlignment {
  glm::dvec3 polycubeMin{0.0}, meshMin{0.0}, scale{1.0};
  static LoopAlignment between(const std::vector<glm::dvec3>& polycube, const std::vector<glm::dvec3>& mesh);
  glm::dvec3 apply(const glm::dvec3& p) const { return meshMin + (p - polycubeMin) * scale; }
  double lengthScale() const { return (scale.x + scale.y + scale.z) / 3.0; }
};

// How far apart two loops are once P is aligned to M: the distance between their centroids
// plus the difference of their radii (length / 2 pi), so that a loop around one bar is far
// from a loop around two bars with the same centroid.
double loopDistance(const LevelContour& meshLoop, const LevelContour& polycubeLoop, const LoopAlignment& alignment);

// The level-set graph of `field` on `mesh` with its contours; see the file comment.
class LevelSetGraph {
public:
  LevelSetGraph(const TriangleMesh& mesh, const std::vector<double>& field, int levels);

  int cycleCount() const { return cycles_; }
  // Chains of contours that lie on a cycle of the graph after the cuts made so far.
  std::vector<std::vector<uint32_t>> cuttableChains() const;
  // The contour's curve (computed on demand) and its level.
  LevelContour contour(uint32_t node) const;
  double level(uint32_t node) const;
  // Removes the contour from the graph, as cutting the surface along it would.
  void cut(uint32_t node);

private:
  class Builder;  // the construction, level by level
  bool connectedWithout(uint32_t node) const;

  const TriangleMesh& mesh_;
  const std::vector<double>& field_;
  std::shared_ptr<const SurfaceGraph> graph_;
  std::vector<double> levels_;
  struct Node {
    bool contour = false;
    int levelIndex = 0;
    std::vector<uint32_t> crossingEdges;  // contours: the mesh edges (a, b) the contour crosses
    std::vector<uint32_t> neighbours;
  };
  std::vector<Node> nodes_;
  std::vector<bool> removed_;
  int cycles_ = 0;
};

struct TunnelLoopPair {
  LevelContour mesh, polycube;
};

struct TunnelLoopInput {
  const TriangleMesh* surface = nullptr;
  uint32_t source = 0, sink = 0;  // control point vertices
};

// g matched loops on M and P, sorted by P's field value (exact ties by P's centroid); throws
// InputError (naming the tunnel and what to do) when either surface does not show g tunnels
// between the control points, or when the loops do not match one to one by position.
std::vector<TunnelLoopPair> findTunnelLoops(const TunnelLoopInput& mesh, const TunnelLoopInput& polycube,
                                            int genus, const TunnelLoopOptions& options = {});

// The match check on its own: pair i must be mutually nearest (loopDistance) among all the
// loops. Throws InputError for different counts or a loop nearer to another tunnel's.
void checkTunnelMatch(const std::vector<LevelContour>& meshLoops, const std::vector<LevelContour>& polycubeLoops,
                      const LoopAlignment& alignment, bool controlPointsGiven = true);

// The loop resampled to `count` points by arc length, starting at the point farthest along a
// fixed oblique direction (a corner of the polycube's loop, the matching bend of the mesh's).
std::vector<glm::dvec3> loopStrokePoints(const LevelContour& loop, int count);

// For a mesh of genus > 0: snaps the file's two control points to the nearest vertices of M
// and of P (refined as the strokes' P is), finds the matched tunnel loops and appends them
// to `file` as closed strokes "tunnel-1", "tunnel-2", ... marked `generated`. Throws
// InputError (prefixed with `source`) without two control points, for a control point off
// its surface, or for two that land on the same vertex.
struct TunnelStrokeOptions {
  double snapToleranceFraction = 0.02;  // of each surface's bounding-box diagonal
  int polycubeRefinement = 8;           // as StrokeOptions::polycubeRefinement
  TunnelLoopOptions loops;
};
std::vector<TunnelLoopPair> addTunnelStrokes(StrokeFile& file, const TriangleMesh& mesh,
                                             const TriangleMesh& polycubeTriangles, int genus,
                                             const std::string& source, const TunnelStrokeOptions& options = {});

}  // namespace cubist
