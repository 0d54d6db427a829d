// The automatic polycube: voxelisation by ray parity, and the mended voxel set as a valid
// polycube of the mesh's genus near the target square count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cubist/baker/polycube/auto_polycube.h"
#include "cubist/baker/input/mesh_input.h"
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include "generated_meshes.h"

namespace {

using namespace cubist;

TEST(AutoPolycube, VoxelisedTorusHasTheTorusVolume) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 128, 48);
  const SurfaceQuery query(torus);
  const double cell = 0.05;
  const glm::ivec3 dims(60, 20, 60);
  const auto filled = voxelise(query, glm::dvec3(-1.5, -0.5, -1.5), cell, dims);
  std::size_t count = 0;
  for (uint8_t f : filled) count += f;
  const double volume = 2.0 * std::numbers::pi * std::numbers::pi * 1.0 * 0.35 * 0.35;
  EXPECT_NEAR(double(count) * cell * cell * cell, volume, 0.03 * volume);
  // The centre of the ring is empty, the tube's core is filled.
  EXPECT_EQ(filled[(std::size_t(10) * 60 + 30) * 60 + 30], 0);
  EXPECT_EQ(filled[(std::size_t(10) * 60 + 30) * 60 + 50], 1);  // x = 1.025 on the core circle
}

// The control points of a rounded square ring (a 3 x 3 slab with one hole, 1.5 wide along x
// and y): at the ends of x or y, on the first outermost vertex, which the rounding leaves near
// a corner, or on the end's middle, beside the box's centre line; both on M and beside it on P.
TEST(AutoPolycube, ControlPointsAtTheOutermostVerticesOrTheEndsMiddles) {
  const Polycube slab = parsePolycube(test::slabWithHoleCellsJson(3, 3, 1, 0.5, {{1, 1}}), "slab");
  const TriangleMesh ring = test::roundedPolycubeMesh(slab, 3, 20);
  const TriangleMesh p = triangulate(buildPolycubeSurface(slab, "slab").mesh);
  const auto outermost = automaticControlPoints(ring, p, 1);
  const auto middles = automaticControlPoints(ring, p, 1, glm::dmat3(1.0), ControlPointPlacement::EndMiddle);
  const BoundingBox box = boundingBox(ring.positions);
  const glm::dvec3 centre = 0.5 * (box.min + box.max);
  for (const bool atMiddles : {false, true}) {
    const auto& points = atMiddles ? middles : outermost;
    const glm::dvec3 apart = glm::abs(points[1].mesh - points[0].mesh);
    const int axis = apart.x >= apart.y ? 0 : 1;
    EXPECT_NEAR(points[0].mesh[axis], box.min[axis], 0.02 * 1.5);
    EXPECT_NEAR(points[1].mesh[axis], box.max[axis], 0.02 * 1.5);
    for (const StrokeControlPoint& c : points) {
      EXPECT_LT(glm::length(c.polycube - c.mesh), 0.1);
      glm::dvec3 off = c.mesh - centre;
      off[axis] = 0.0;
      if (atMiddles) EXPECT_LT(glm::length(off), 0.02);
      else EXPECT_GT(glm::length(off), 0.3);  // measured 0.64: near the ring's corners
    }
  }
}

TEST(AutoPolycube, ValidPolycubesOfTheMeshsGenusNearTheTarget) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 96, 32);
  const LoadedMesh holes = loadMesh(std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes" / "3holes.off");
  for (const auto& [mesh, genus] : {std::pair{&torus, 1}, std::pair{&holes.mesh, 3}}) {
    const SurfaceQuery query(*mesh);
    const AutoPolycube result = buildAutomaticPolycube(*mesh, query, genus, {.targetSquares = 300, .maxAttempts = 10});
    const PolycubeSurface surface = buildPolycubeSurface(result.polycube, "automatic");  // throws if invalid
    EXPECT_EQ(surface.genus, genus);
    EXPECT_GT(result.squares, 300u * 4 / 5);
    EXPECT_LT(result.squares, 300u * 5 / 4);
    // The written text is the polycube.
    const Polycube parsed = parsePolycube(result.json, "automatic");
    EXPECT_EQ(parsed.cells, result.polycube.cells);
    EXPECT_EQ(parsed.cellSize, result.polycube.cellSize);
    EXPECT_EQ(parsed.origin, result.polycube.origin);
  }
}

// The farthest mesh vertex from the polycube's cells, in cells (identity rotation).
double farthestVertexInCells(const TriangleMesh& mesh, const Polycube& polycube) {
  double farthest = 0.0;
  for (const glm::dvec3& p : mesh.positions) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const glm::ivec3& cell : polycube.cells) {
      const glm::dvec3 low = polycube.origin + polycube.cellSize * glm::dvec3(cell);
      const glm::dvec3 outside = glm::max(glm::max(low - p, p - (low + polycube.cellSize)), glm::dvec3(0.0));
      nearest = std::min(nearest, glm::length(outside));
    }
    farthest = std::max(farthest, nearest);
  }
  return farthest / polycube.cellSize;
}

// The cow's legs are 0.6-0.8 of a cell thick at 500 squares: no cell centre falls in them,
// and the cells given to their vertices touched the body only at edges and corners, so they
// were dropped with the other pieces. Joined by runs of cells along M, every vertex is within
// a cell of the polycube (measured 0.87; the hooves were 3.7 cells out).
TEST(AutoPolycube, ThinLegsAreJoinedToTheBodyByRunsOfCells) {
  const LoadedMesh cow = loadMesh(std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes" / "cow.off");
  const SurfaceQuery query(cow.mesh);
  const AutoPolycube joined = buildAutomaticPolycube(cow.mesh, query, 0, {.targetSquares = 500});
  EXPECT_LT(farthestVertexInCells(cow.mesh, joined.polycube), 1.0);
  EXPECT_EQ(buildPolycubeSurface(joined.polycube, "cow").genus, 0);
  const AutoPolycube unjoined = buildAutomaticPolycube(cow.mesh, query, 0, {.targetSquares = 500, .thinPartReach = 0});
  EXPECT_GT(farthestVertexInCells(cow.mesh, unjoined.polycube), 3.0);
}

bool filledAt(const Polycube& polycube, const glm::ivec3& cell) {
  return std::find(polycube.cells.begin(), polycube.cells.end(), cell) != polycube.cells.end();
}

glm::ivec3 cellAt(const Polycube& polycube, const glm::dvec3& p) {
  return glm::ivec3(glm::floor((p - polycube.origin) / polycube.cellSize));
}

// The cow's tail hangs 0.01-0.02 from its rump, under half a cell at 500 squares: voxelised, the
// rump's cube faces lay beside both, and the map left the tail uncovered (0.0886 of the
// diagonal). Separated, the tail's cells beside the rump are an empty slot, the cells one
// further out a column of its own, and a closed stroke pairs the tail's cross-section with the
// column's: every mesh point of it in a slot cell, its polycube points on the faces of the
// filled cell beside that, and the rump's cell on the slot's other side.
TEST(AutoPolycube, TheCowsTailGetsAColumnOfItsOwnBesideASlot) {
  const LoadedMesh cow = loadMesh(std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes" / "cow.off");
  const SurfaceQuery query(cow.mesh);
  const AutoPolycube separated = buildAutomaticPolycube(cow.mesh, query, 0, {.targetSquares = 500});
  ASSERT_EQ(separated.thinPartLoops.size(), 1u);
  const ThinPartLoop& loop = separated.thinPartLoops[0];
  ASSERT_GE(loop.meshPoints.size(), 6u);  // 10 of M's vertices (measured)
  ASSERT_GE(loop.polycubePoints.size(), 6u);
  const Polycube& pc = separated.polycube;
  glm::dvec3 onPolycube(0.0);
  for (const glm::dvec3& p : loop.polycubePoints) onPolycube += p / double(loop.polycubePoints.size());
  const glm::ivec3 column = cellAt(pc, onPolycube);
  EXPECT_TRUE(filledAt(pc, column));
  for (const glm::dvec3& p : loop.meshPoints) {
    EXPECT_LT(p.x, -0.43);  // the tail, behind the rump
    const glm::ivec3 slot = cellAt(pc, p);
    EXPECT_FALSE(filledAt(pc, slot));
    const glm::ivec3 away = column - slot;
    ASSERT_EQ(std::abs(away.x) + std::abs(away.y) + std::abs(away.z), 1) << "the slot is not beside the column";
    EXPECT_TRUE(filledAt(pc, slot - away)) << "no body on the slot's other side";
  }
  for (const glm::dvec3& p : loop.polycubePoints) {
    const glm::dvec3 inCells = (p - pc.origin) / pc.cellSize - glm::dvec3(column);
    const double fromCentre = std::max(std::abs(inCells.x - 0.5), std::abs(inCells.z - 0.5));  // the column runs along y
    EXPECT_NEAR(fromCentre, 0.5, 1e-9) << "a polycube point off the column's faces";
  }
  EXPECT_EQ(buildPolycubeSurface(pc, "cow").genus, 0);

  const AutoPolycube glued = buildAutomaticPolycube(cow.mesh, query, 0, {.targetSquares = 500, .separateGluedParts = false});
  EXPECT_TRUE(glued.thinPartLoops.empty());
  EXPECT_FALSE(filledAt(glued.polycube, column));
}

// A mesh with no part near the body in space but far from it along M gets none separated.
TEST(AutoPolycube, SpotHasNoGluedParts) {
  const LoadedMesh spot = loadMesh(std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes" / "spot.obj");
  const SurfaceQuery query(spot.mesh);
  EXPECT_TRUE(buildAutomaticPolycube(spot.mesh, query, 0, {.targetSquares = 500}).thinPartLoops.empty());
}

// Simplifying keeps the lattice (the cell size is chosen before it) and the genus, moves every
// vertex of M no further than a cell from the cells, and takes a third of the irregularity
// off (measured: spot 248 -> 152, 3holes 178 -> 112 at 0.25). Each simplification names the
// cells it changed, which give back the unsimplified polycube bit for bit (what the map is made
// on); each lighter try changes fewer cells; off, there are none.
TEST(AutoPolycube, SimplifyingLeavesFewerIrregularLatticeVerticesOnTheSameLattice) {
  const std::filesystem::path meshes = std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes";
  for (const auto& [name, genus] : {std::pair{"spot.obj", 0}, std::pair{"3holes.off", 3}}) {
    SCOPED_TRACE(name);
    const LoadedMesh loaded = loadMesh(meshes / name);
    const SurfaceQuery query(loaded.mesh);
    const AutoPolycube plain =
        buildAutomaticPolycube(loaded.mesh, query, genus, {.targetSquares = 500, .simplifyTolerance = 0.0});
    const AutoPolycube simple =
        buildAutomaticPolycube(loaded.mesh, query, genus, {.targetSquares = 500, .simplifyTolerance = 0.25});
    EXPECT_TRUE(plain.simplifications.empty());
    EXPECT_EQ(simple.json, plain.json);  // the unsimplified polycube is the same
    EXPECT_EQ(simple.irregularity, plain.irregularity);
    ASSERT_GE(simple.simplifications.size(), 2u);
    const SimplifiedPolycube& first = simple.simplifications.front();
    EXPECT_EQ(first.tolerance, 0.25);
    EXPECT_GT(first.cellsChanged, 0u);
    EXPECT_LT(first.irregularity, plain.irregularity * 3 / 4);
    EXPECT_EQ(first.polycube.cellSize, plain.polycube.cellSize);
    EXPECT_EQ(first.polycube.origin, plain.polycube.origin);
    EXPECT_EQ(buildPolycubeSurface(first.polycube, "simplified").genus, genus);
    EXPECT_LE(farthestVertexInCells(loaded.mesh, first.polycube), 1.0);
    for (std::size_t i = 0; i < simple.simplifications.size(); ++i) {
      const SimplifiedPolycube& s = simple.simplifications[i];
      EXPECT_EQ(s.polycube.unsimplifiedAdd.size() + s.polycube.unsimplifiedRemove.size(), s.cellsChanged);
      EXPECT_EQ(polycubeJson(unsimplifiedPolycube(parsePolycube(s.json, "simplified"))), plain.json) << "try " << i;
      if (i > 0) {
        EXPECT_EQ(s.tolerance, simple.simplifications[i - 1].tolerance * 0.5);
        EXPECT_LE(s.cellsChanged, simple.simplifications[i - 1].cellsChanged);
      }
    }
  }
}

TEST(AutoPolycube, PrincipalAxesRecoverATurnedSlab) {
  // The rounded two-hole slab is 2.5 x 1.5 x 0.5: three distinct spreads.
  const Polycube slab = parsePolycube(test::slabWithHolesJson(2, 1, 0.5, {0, 0, 0}), "slab");
  TriangleMesh mesh = test::roundedPolycubeMesh(slab, 2, 10);
  const double a = 0.5, b = 0.3;  // radians about z, then about x
  const glm::dmat3 rz(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  const glm::dmat3 rx(1, 0, 0, 0, std::cos(b), std::sin(b), 0, -std::sin(b), std::cos(b));
  const glm::dmat3 turn = rx * rz;
  for (glm::dvec3& p : mesh.positions) p = turn * p;
  const glm::dmat3 axes = principalAxes(mesh);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(glm::dot(axes[k], turn[k])), 1.0, 1e-3) << "axis " << k;
  EXPECT_NEAR(glm::determinant(axes), 1.0, 1e-9);
  // A polycube on those axes is as good as the unturned slab's on the world axes.
  const SurfaceQuery turned(mesh);
  const AutoPolycube onAxes = buildAutomaticPolycube(mesh, turned, 2, {.targetSquares = 200, .maxAttempts = 10, .alignPrincipalAxes = true});
  EXPECT_EQ(buildPolycubeSurface(onAxes.polycube, "turned").genus, 2);
  EXPECT_EQ(parsePolycube(onAxes.json, "turned").rotation, onAxes.polycube.rotation);  // written exactly
}

}  // namespace

namespace {

std::size_t irregularSurfaceVertices(const cubist::Polycube& p) {
  const cubist::PolycubeSurface s = cubist::buildPolycubeSurface(p, "polycube");
  std::vector<int> valence(s.mesh.positions.size(), 0);
  for (const auto& q : s.mesh.quads)
    for (uint32_t v : q) ++valence[v];
  return std::size_t(std::count_if(valence.begin(), valence.end(), [](int k) { return k != 4; }));
}

}  // namespace

// The corner budget: spot voxelised at 500, 125 and 56 squares has 226, 92 and 32 irregular
// lattice vertices, so a budget of 90 takes base split 3, a budget of 100 split 2, and none
// split 1. The kept polycube has about base-faces / k^2 squares, its corners are counted
// on its own surface (the split adds none), and its simplifications share its split.
TEST(AutoPolycube, TheCornerBudgetPicksTheSmallestSplitWithinIt) {
  const std::filesystem::path meshes = std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes";
  const LoadedMesh spot = loadMesh(meshes / "spot.obj");
  const SurfaceQuery query(spot.mesh);
  const AutoPolycube none = buildAutomaticPolycube(spot.mesh, query, 0, {.targetSquares = 500});
  EXPECT_EQ(none.polycube.baseSplit, 1);
  ASSERT_EQ(none.splitsConsidered.size(), 1u);
  for (const int budget : {90, 100}) {
    SCOPED_TRACE(budget);
    const AutoPolycube coarse = buildAutomaticPolycube(spot.mesh, query, 0, {.targetSquares = 500, .maxCorners = budget});
    ASSERT_GE(coarse.splitsConsidered.size(), 2u);
    const SplitCandidate& last = coarse.splitsConsidered.back();
    EXPECT_EQ(coarse.polycube.baseSplit, last.baseSplit);
    EXPECT_GT(coarse.polycube.baseSplit, 1);
    EXPECT_LE(coarse.corners, std::size_t(budget));
    EXPECT_EQ(coarse.corners, irregularSurfaceVertices(coarse.polycube));
    for (std::size_t i = 0; i + 1 < coarse.splitsConsidered.size(); ++i)
      EXPECT_GT(coarse.splitsConsidered[i].corners, std::size_t(budget)) << "split " << i + 1;
    EXPECT_EQ(coarse.splitsConsidered.front().corners, none.corners);
    const double faces = double(coarse.squares) * coarse.polycube.baseSplit * coarse.polycube.baseSplit;
    EXPECT_GT(faces, 500.0 / 1.5);
    EXPECT_LT(faces, 500.0 * 1.5);
    EXPECT_EQ(parsePolycube(coarse.json, "written").baseSplit, coarse.polycube.baseSplit);
    for (const SimplifiedPolycube& s : coarse.simplifications) EXPECT_EQ(s.polycube.baseSplit, coarse.polycube.baseSplit);
  }
}
