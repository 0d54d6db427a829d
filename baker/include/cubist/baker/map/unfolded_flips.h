#pragma once
// Grid triangles turned over on M itself (beyond the paper).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/mesh.h"

namespace cubist {

// Beyond the paper: grid triangles turned over on M itself, not only against its normals.
// The flip test of the metrics compares a grid triangle's chord with M's normals at its
// corners; across a sharp crease a triangle turned over in the surface can still face them,
// so that test misses it. Here a triangle whose corners lie on one of M's triangles, or on
// two sharing an edge, is laid flat in the plane of its first corner's triangle (the other
// turned about the shared edge into it) and tested there; one whose corners lie on three
// triangles, or on two meeting at a vertex, is not measured.
struct UnfoldedFlips {
  std::vector<uint32_t> flipped;  // grid triangles, increasing (2q, 2q + 1 for quad q)
  std::size_t measured = 0;
};
UnfoldedFlips unfoldedFlips(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map);
// The same test for one grid triangle; nothing where it is not measured.
std::optional<bool> gridTriangleTurnedOverOnM(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                              uint32_t triangle);

}  // namespace cubist
