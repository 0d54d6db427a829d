// The automatic polycube's simplification (baker/src/voxel_simplify.h): cells that M crosses
// near their centre take the state with fewer irregular lattice vertices, never changing the
// voxels' topology or leaving a vertex of M uncovered.
#include <gtest/gtest.h>

#include "cubist/engine/polycube.h"
#include "cubist/baker/polycube/voxel_simplify.h"

namespace {

using namespace cubist;

PolycubeSurface surfaceOf(const Voxels& v) {
  Polycube polycube;
  for (std::size_t i = 0; i < v.filled.size(); ++i)
    if (v.filled[i]) polycube.cells.push_back(v.cell(i));
  return buildPolycubeSurface(polycube, "simplified voxels");
}

Voxels emptyVoxels(const glm::ivec3& dims) {
  Voxels v;
  v.dims = dims;
  v.filled.assign(std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z), 0);
  return v;
}

void fillBox(Voxels& v, const glm::ivec3& from, const glm::ivec3& to) {
  for (int z = from.z; z <= to.z; ++z)
    for (int y = from.y; y <= to.y; ++y)
      for (int x = from.x; x <= to.x; ++x) v.filled[v.index({x, y, z})] = 1;
}

// Filled cells wholly inside M, empty ones wholly outside: nothing ambiguous.
std::vector<float> exactOccupancy(const Voxels& v) { return std::vector<float>(v.filled.begin(), v.filled.end()); }

// A slab whose flat top has one-cell bumps and dents where M bulges or sinks by under half a
// cell, and one bump that M's thin part fills only a tenth of.
struct NoisySlab {
  Voxels voxels = emptyVoxels({12, 10, 8});
  std::vector<float> occupancy;
  Voxels flat = emptyVoxels({12, 10, 8});  // the slab with only the thin part's bump
  NoisySlab() {
    fillBox(flat, {1, 1, 1}, {10, 8, 4});
    flat.filled[flat.index({5, 7, 5})] = 1;
    voxels = flat;
    occupancy = exactOccupancy(voxels);
    occupancy[voxels.index({5, 7, 5})] = 0.1f;
    for (const glm::ivec3& bump : {glm::ivec3(3, 3, 5), glm::ivec3(7, 4, 5)}) {
      voxels.filled[voxels.index(bump)] = 1;
      occupancy[voxels.index(bump)] = 0.4f;
    }
    for (const glm::ivec3& dent : {glm::ivec3(8, 2, 4), glm::ivec3(2, 6, 4)}) {
      voxels.filled[voxels.index(dent)] = 0;
      occupancy[voxels.index(dent)] = 0.6f;
    }
  }
};

TEST(VoxelSimplify, BumpsAndDentsNearHalfFullAreLevelledAndNothingElse) {
  NoisySlab slab;
  Voxels v = slab.voxels;
  const VoxelSimplifyResult result =
      simplifyVoxels(v, slab.occupancy, std::vector<uint8_t>(v.filled.size(), 0), {0.25});
  EXPECT_EQ(v.filled, slab.flat.filled) << "the two bumps emptied, the two dents filled, the thin part's bump kept";
  EXPECT_EQ(result.emptiedCells, 2u);
  EXPECT_EQ(result.filledCells, 2u);
  EXPECT_EQ(result.irregularityBefore, latticeIrregularity(slab.voxels));
  EXPECT_EQ(result.irregularityAfter, latticeIrregularity(slab.flat));
  EXPECT_LT(result.irregularityAfter, result.irregularityBefore);
  EXPECT_EQ(surfaceOf(v).genus, 0);
}

TEST(VoxelSimplify, AZeroToleranceKeepsTheVoxelisation) {
  NoisySlab slab;
  Voxels v = slab.voxels;
  const VoxelSimplifyResult result =
      simplifyVoxels(v, slab.occupancy, std::vector<uint8_t>(v.filled.size(), 0), {0.0});
  EXPECT_EQ(v.filled, slab.voxels.filled);
  EXPECT_EQ(result.irregularityAfter, result.irregularityBefore);
}

// Filling a ring's one-cell hole would lose its corners, but closes the tunnel: no cell of it
// is a simple point, so the ring keeps its genus while a bump beside it is levelled.
TEST(VoxelSimplify, ARingWhoseEveryCellIsAmbiguousKeepsItsHole) {
  Voxels v = emptyVoxels({9, 9, 4});
  fillBox(v, {1, 1, 1}, {7, 7, 1});
  v.filled[v.index({4, 4, 1})] = 0;
  v.filled[v.index({2, 2, 2})] = 1;
  ASSERT_EQ(surfaceOf(v).genus, 1);
  const VoxelSimplifyResult result =
      simplifyVoxels(v, std::vector<float>(v.filled.size(), 0.5f), std::vector<uint8_t>(v.filled.size(), 0), {0.5});
  EXPECT_GT(result.filledCells + result.emptiedCells, 0u);
  EXPECT_FALSE(v.at({2, 2, 2})) << "the bump was not levelled";
  EXPECT_EQ(surfaceOf(v).genus, 1);
  EXPECT_FALSE(v.at({4, 4, 1})) << "the hole was filled";
}

// A vertex of M keeps a filled cell within one cell of its own: the bumps it lies above stay.
TEST(VoxelSimplify, EveryVertexOfTheMeshStaysCovered) {
  NoisySlab slab;
  Voxels v = slab.voxels;
  std::vector<uint8_t> vertexCells(v.filled.size(), 0);
  vertexCells[v.index({3, 3, 6})] = 1;  // two cells over the slab, one over the bump
  simplifyVoxels(v, slab.occupancy, vertexCells, {0.25});
  EXPECT_TRUE(v.at({3, 3, 5})) << "the bump under a vertex was emptied";
  EXPECT_FALSE(v.at({7, 4, 5})) << "the bump under no vertex stays";
}

}  // namespace
