#pragma once
// Internal to the polycube map: untangling of a fold region by the foldover-free energy of
// Garanzha, Kaporin, Kudryavtseva, Protais, Ray and Sokolov ("Foldover-free maps in 50 lines
// of code", SIGGRAPH 2021), for the folds the local vertex moves of untangleMap cannot undo.
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/baker/map/mesh_projector.h"

namespace cubist::detail {

struct FoldoverFreeOptions {
  double theta = 1.0 / 128.0;  // weight of the area term against the shape term
  int outerIterations = 200;   // regularisations (each a smaller epsilon), at most
  int sweeps = 20;             // Gauss-Seidel sweeps over the region per regularisation
  int patience = 40;           // regularisations without the worst fold opening further
  int polish = 10;             // regularisations after the region first has no fold
};

// Moves the grid vertices of `region` (the rest held) along M to lower
// sum_t A_t ((1 - theta) |J_t|^2 + theta (det J_t^2 + 1)) / chi(det J_t, eps), over the grid
// triangles with a corner in the region, J_t the map from the triangle on P (scaled by
// `areaScale` to M's area) to its image in the tangent plane of the sum of its corners' mesh
// face normals (the plane in which the metrics test flips). chi(D, eps) = (D + sqrt(eps^2 +
// D^2)) / 2 is positive for every D, so the energy is finite on folded triangles and pushes
// them open; as eps falls it becomes a barrier. Keeps, of the states with no folded triangle in
// the region, the one whose smallest determinant is largest (or leaves the region folded).
// `trianglesOfVertex`: the grid triangles at each grid vertex (2q and 2q + 1 for quad q).
void untangleByEnergy(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                      const MeshProjector& projector, const Adjacency& trianglesOfVertex,
                      const std::vector<uint32_t>& region, double areaScale, const FoldoverFreeOptions& options = {});

}  // namespace cubist::detail
