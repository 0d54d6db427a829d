#pragma once
// A thin part of M that hangs less than a cell from the body (a tail lying along a flank)
// leaves no empty cell between the two: the body's cube faces there lie beside two
// sheets of M that are near in space but far apart along M, and the map can give each face to
// only one of them, so the part is left uncovered. Such a part is found from the body's faces
// whose empty cell beside them (or whose own cell, before the sheet M first crosses from its
// centre) holds vertices far along M from where the body's own surface leaves through that
// face; it is separated by emptying those cells (a slot) and filling the cells one step
// further out (a column of its own), and a closed stroke around its middle pairs it with that
// column. The cuts that leave the polycube valid and of M's genus (the tip's resting cells,
// body cells touching the column at an edge or corner) are made here; the checks that the
// result is valid, and that its stroke snaps and segments, are the caller's.
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/baker/polycube/thin_part_loop.h"
#include "cubist/engine/mesh.h"
#include "cubist/baker/polycube/voxels.h"

namespace cubist {

class SurfaceGraph;
class SurfaceQuery;

struct GluedPartOptions {
  // A vertex in the cell beside a body face lies on another sheet when M's edge paths to it from
  // where the body's surface crosses the face's axis are longer than this many cells.
  double farAlongM = 4.0;
  // Runs of such cells shorter than this along the body are left to the map. Two is short
  // enough to find a thin part at about the default square count; a run with no closed
  // cross-section of M inside it gets no column, so a low value adds no false parts.
  int minRun = 2;
  int maxLoopVertices = 64;  // a part whose cross-section has more of M's vertices is no thin part
};

struct GluedPart {
  glm::ivec3 away{0};              // the face step from the body toward the part
  std::vector<glm::ivec3> slot;    // emptied: the part's cells beside the body, and filled cells
                                   // where only the part's surface touches the body
  std::vector<glm::ivec3> column;  // filled: the slot moved one step away, and the cell joining
                                   // it to the body where M joins the part to it
  std::vector<glm::ivec3> joins;   // kept: the filled cells where M joins the part to the body
  std::vector<glm::ivec3> beyondTip;  // filled cells further along past the tip's, in order
  ThinPartLoop loop;
  std::vector<uint32_t> loopVertices;  // the loop's mesh side, as M's vertices
};

// The glued parts of M at the voxel set `voxels`, each with its stroke; parts whose stroke
// cannot be placed (no closed cross-section of M, or a column cell without four free sides)
// are left out.
std::vector<GluedPart> findGluedParts(const Voxels& voxels, const TriangleMesh& mesh, const SurfaceGraph& graph,
                                      const SurfaceQuery& meshQuery, const LatticeFrame& frame,
                                      const GluedPartOptions& options = {});

// Empties each part's slot, fills its column and joins, and mends the edge and corner contacts
// that leaves beside a column by emptying body cells. With `beyondTip` > 0, that many cells past
// the tip are emptied too (their cells one step away filled), for a tip resting on the body
// through more than one cell.
void separateGluedParts(Voxels& voxels, const std::vector<GluedPart>& parts, std::size_t beyondTip = 0);

}  // namespace cubist
