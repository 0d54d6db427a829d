#pragma once
// Simplifies the automatic polycube's voxels toward fewer corners: a voxelised slope is a
// staircase of one-cell steps, and each step's ends are irregular vertices of the base mesh.
// Where M crosses a cell near its centre, filled and empty are equally faithful to M, so such
// cells may take whichever state leaves fewer irregular lattice vertices around them. A cell
// changes only where that keeps every 2 x 2 x 2 block manifold, the voxel set's topology (a
// simple point), and every vertex of M within a cell of a filled one; and at most once, so the
// polycube never moves more than that one ambiguous layer from the voxelisation.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/baker/polycube/voxels.h"

namespace cubist {

struct VoxelSimplifyOptions {
  // A cell may change when the fraction of it inside M is within this of one half; 0 changes
  // nothing.
  double occupancyTolerance = 0.25;
  int maxPasses = 8;
};

struct VoxelSimplifyResult {
  std::size_t filledCells = 0, emptiedCells = 0;
  long irregularityBefore = 0, irregularityAfter = 0;  // sum over lattice vertices of |valence - 4|
};

// Sum over the surface's lattice vertices of |valence - 4|.
long latticeIrregularity(const Voxels& v);

// `occupancy`: the fraction of each cell inside M; `vertexCells`: 1 where a vertex of M lies.
VoxelSimplifyResult simplifyVoxels(Voxels& v, const std::vector<float>& occupancy,
                                   const std::vector<uint8_t>& vertexCells, const VoxelSimplifyOptions& options = {});

}  // namespace cubist
