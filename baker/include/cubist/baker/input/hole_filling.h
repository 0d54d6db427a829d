#pragma once
// Hole filling after Liepa, "Filling holes in meshes" (SGP 2003): every boundary loop is
// triangulated by dynamic programming (minimal dihedral angle, then minimal area), the
// patch is refined until its edge lengths match the surrounding mesh, and its interior
// vertices are faired (bi-Laplacian, hole boundary and the ring around it fixed).
//
// Beyond Liepa: a patch that the fairing lays onto the mesh itself (the hole of a flat open
// mesh, a sheet, whose fair patch is the sheet's own other side: a closed surface of no
// volume that no map can be laid on) is inflated into a dome over the hole instead, of round
// cross-section, as a sketched outline is inflated (docs/design/mesh-repair.md).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/engine/mesh.h"

namespace cubist {

// Boundary loops of an edge-manifold, vertex-manifold, consistently oriented triangle
// list. Each loop lists vertices in the direction of its boundary halfedges, i.e. the
// opposite of the adjacent faces' edges, so a patch triangle (l[i], l[i+1], x) has the
// orientation of the mesh.
std::vector<std::vector<uint32_t>> findBoundaryLoops(
    const std::vector<std::array<uint32_t, 3>>& triangles);

struct HoleFillingOptions {
  bool refine = true;  // split and relax the patch to the surrounding edge density
  bool fair = true;    // bi-Laplacian fairing of the new interior vertices
  // Liepa's density factor alpha: a patch triangle is split while its centroid is
  // farther than sigma/alpha from all its corners (sigma: local mean edge length).
  double densityFactor = 1.4142135623730951;
  int maxRefinementPasses = 100;  // safety cap; refinement normally stops far earlier
  // A faired patch lies on the mesh when at least half of its new vertices are within this
  // fraction of the hole's size (its boundary's bounding-box diagonal) of the rest of the mesh.
  double onMeshTolerance = 0.01;
  // Such a patch is lifted off the mesh along its normal by inflation * sqrt(u), where
  // -Laplacian(u) = 4 on the patch and u = 0 on the hole: for a round hole of radius R the
  // height is inflation * sqrt(R^2 - r^2), a hemisphere at 1. 0 leaves such patches flat.
  double inflation = 1.0;
};

struct HoleFillingResult {
  std::size_t holesFilled = 0;
  std::size_t holesInflated = 0;   // patches that lay on the mesh, lifted into domes
  std::size_t trianglesAdded = 0;  // appended at the end of mesh.triangles
  std::size_t verticesAdded = 0;   // appended at the end of mesh.positions
};

// Closes every boundary loop of `mesh` (which must be edge- and vertex-manifold and
// consistently oriented). Throws InputError (without a file name; the caller adds it)
// when a hole cannot be triangulated without creating a non-manifold edge.
HoleFillingResult fillHoles(TriangleMesh& mesh, const HoleFillingOptions& options = {});

}  // namespace cubist
