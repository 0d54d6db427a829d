#pragma once
// Zero-input bakes: a polycube and correspondences made from the mesh alone, written out as
// polycube.json and strokes.json for the artist to edit (beyond the paper).
//
// The polycube is M voxelised: a cell is filled when its centre is inside M by a majority
// of three ray-parity votes (one column of Embree rays along each axis). The voxel set is
// then made a valid polycube: one face-connected piece, no enclosed cavities, and no two
// cells (filled or empty) that meet only along an edge or at a corner, which is mended by
// filling an empty cell there. The cell size starts from the target square count and the
// mesh's area and is adjusted until the surface has the mesh's genus and about the target
// number of squares. Thin parts far from every filled cell are joined to the body by runs
// of cells along M; a thin part glued within a cell of the body gets a column of its own
// beside an empty slot, and a stroke around it (glued_parts.h). Then, by default, cells that M
// crosses near their centre are simplified toward fewer corners (voxel_simplify.h), and
// cubist-bake carries the map made on the voxelisation to the simplified polycube (map_carry.h).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/polycube/thin_part_loop.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/engine/mesh.h"
#include "cubist/engine/polycube.h"

namespace cubist {

struct AutoPolycubeOptions {
  int targetSquares = 500;  // base faces: squares times baseSplit squared
  // The corner budget: the polycube's irregular lattice vertices (each an irregular vertex of
  // the base mesh, whose faces become Gregory patches). The base faces come from a polycube
  // voxelised at targetSquares / k^2 squares, each square split k x k (base_split k), for the
  // smallest k from 1 to maxBaseSplit whose voxelisation has at most this many corners (a
  // split adds only valence-4 vertices); where none has, the one with the fewest. <= 0: k = 1,
  // the voxelisation alone. cubist-bake passes its --max-corners (AutomaticPolycubeSettings).
  int maxCorners = 0;
  int maxBaseSplit = 3;
  int minSquares = 40;  // no split below this many squares (the shape's parts need cells)
  int maxAttempts = 10;
  // Voxelise in the frame of M's principal axes (area-weighted PCA; polycube.json then has a
  // "rotation") instead of the world axes, for meshes that are not axis-aligned.
  bool alignPrincipalAxes = false;
  // Mesh vertices with no filled cell within this many cells are joined to the body by a run
  // of cells along M (thin parts such as legs; see connectThinParts); 0: none joined.
  int thinPartReach = 2;
  // Give a thin part that hangs less than a cell from the body, far from it along M (a tail
  // lying along a flank), a column of its own one cell out and a stroke around it
  // (glued_parts.h), where that keeps the polycube valid and of the mesh's genus.
  bool separateGluedParts = true;
  // Cells that M crosses near their centre (their fraction inside M within this of one half)
  // may take whichever state leaves fewer irregular lattice vertices (voxel_simplify.h); 0: the
  // voxelisation as it is. The map is made on the voxelisation as it is and carried to the
  // simplified polycube (map_carry.h), for a map made on the simplified polycube from scratch is
  // a new draw (a change to polycube.json's cell order alone can turn a clean map into one
  // with many folds). `simplifyTries` simplifications are offered, each with half the tolerance of the
  // one before, for cubist-bake to keep the first whose carried map meets its bar.
  double simplifyTolerance = 0.25;
  int simplifyTries = 4;  // the last at 1/32, which changes only a few cells
};

// A simplification of the automatic polycube: `polycube` names the cells it changed
// ("unsimplified"), so that the map is made on the polycube before it and carried to it.
struct SimplifiedPolycube {
  double tolerance = 0.0;  // VoxelSimplifyOptions::occupancyTolerance
  Polycube polycube;       // what parsing `json` gives, bit for bit
  std::string json;
  std::size_t squares = 0, cellsChanged = 0;
  long irregularity = 0;  // sum of |valence - 4| over the lattice vertices
};

// One base split the corner budget considered (AutoPolycubeOptions::maxCorners).
struct SplitCandidate {
  int baseSplit = 1;
  int targetSquares = 0;
  std::size_t squares = 0;  // 0: no valid polycube of the mesh's genus at that size
  std::size_t corners = 0;  // irregular lattice vertices, unsimplified
};

struct AutoPolycube {
  Polycube polycube;   // the voxelisation as it is, which the map is made on; parsing `json` gives it
  std::string json;    // polycube.json
  std::size_t squares = 0;
  std::size_t corners = 0;  // irregular lattice vertices (valence other than 4) of `polycube`
  std::vector<SplitCandidate> splitsConsidered;  // in order of k; the kept one has polycube.baseSplit
  int attempts = 0;
  std::vector<ThinPartLoop> thinPartLoops;  // one per separated thin part, for the strokes
  std::size_t thinPartsUnmatched = 0;       // separated, then not, as their strokes did not segment (cubist-bake)
  long irregularity = 0;                    // sum of |valence - 4| over the lattice vertices
  // Most cells changed first, each different from the one before; none where nothing changes.
  std::vector<SimplifiedPolycube> simplifications;
};

// Throws InputError when no cell size within the attempts gives a valid polycube of the
// mesh's genus (naming the genus it got and suggesting --base-faces).
AutoPolycube buildAutomaticPolycube(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, int genus,
                                    const AutoPolycubeOptions& options = {});

// The filled cells of M at the given lattice (exposed for tests): dims cells from origin.
// The lattice's axes are the columns of `rotation`, as in Polycube.
std::vector<uint8_t> voxelise(const SurfaceQuery& meshQuery, const glm::dvec3& origin, double cellSize,
                              const glm::ivec3& dims, const glm::dmat3& rotation = glm::dmat3(1.0));

// M's principal axes as the columns of a rotation (largest spread first, right-handed, each
// axis signed so that its largest component is positive).
glm::dmat3 principalAxes(const TriangleMesh& mesh);

// polycube.json text that parses back to exactly `polycube`.
std::string polycubeJson(const Polycube& polycube);

// Which vertex is an end of an axis: the outermost one, or the one nearest to the bounding
// box's centre line among those within 2% of the extent from the end. A squarish end's
// outermost vertex is whichever corner the rounding made outermost, and a field from corner
// to corner crosses a ring diagonally (a rounded square ring: 11 folds at Hausdorff 0.11 from
// its corners, 0 at 0.0029 from its ends' middles); but a symmetric shape's middles give a
// field with exact ties on P (a 2 x 2 grid of holes: a tunnel stroke bounds an annulus on P),
// so cubist-bake tries the outermost first and the middles where that map folds (bake.h).
enum class ControlPointPlacement { Outermost, EndMiddle };

// The two control points of a zero-input bake of a mesh with handles: the ends of M's
// longest bounding-box axis (in the polycube's frame), else of the next axis, whose harmonic
// field gives tunnel loops on M and P that match one to one by place (tunnel_loops.h), with
// their nearest points on P; the longest axis's when none does.
std::array<StrokeControlPoint, 2> automaticControlPoints(const TriangleMesh& mesh, const TriangleMesh& polycubeTriangles,
                                                         int genus, const glm::dmat3& rotation = glm::dmat3(1.0),
                                                         ControlPointPlacement placement = ControlPointPlacement::Outermost);

// Correspondences for a mesh with no strokes: the lattice vertices serve as samples, paired
// along normals; for genus > 0 the two control points of automaticControlPoints; and a closed
// stroke around each separated thin part (with the lattice samples kept beside the strokes). Returned
// with its strokes.json text (which parses to it).
struct AutoStrokes {
  StrokeFile file;
  std::string json;
};
AutoStrokes automaticStrokes(const TriangleMesh& mesh, const TriangleMesh& polycubeTriangles, int genus,
                             const glm::dmat3& rotation = glm::dmat3(1.0),
                             const std::vector<ThinPartLoop>& thinPartLoops = {},
                             ControlPointPlacement placement = ControlPointPlacement::Outermost);

}  // namespace cubist
