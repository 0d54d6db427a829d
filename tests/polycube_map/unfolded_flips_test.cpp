// Grid triangles turned over on M itself: measured in the unfolding of M's triangles, where the
// metrics' chord test can be fooled across a sharp crease.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/map/unfolded_flips.h"
#include "cubist/baker/map/repair/surface_untangle.h"

namespace {

// Two faces meeting at a knife-edge crease along x (their normals 130 degrees apart), and one
// grid quad whose corners lie on both.
struct Crease {
  cubist::TriangleMesh mesh;
  cubist::GridSurface grid;
  cubist::MapSamples map;
};

// Face A is z = 0, y > 0; face B is A's other side turned about the crease: the point at
// (x, -t) of A's plane, unfolded.
glm::dvec3 onA(double x, double y) { return {x, y, 0.0}; }
glm::dvec3 onB(double x, double t) {
  const double turn = 130.0 * std::numbers::pi / 180.0;
  return {x, -std::cos(turn) * t, -std::sin(turn) * t};
}

Crease crease() {
  Crease c;
  c.mesh.positions = {onA(0.0, 0.0), onA(1.0, 0.0), onA(0.5, 1.0), onB(0.5, 1.0)};
  c.mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
  c.grid.domain.positions = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {1.0, 1.0, 0.0}, {0.0, 1.0, 0.0}};
  c.grid.domain.quads = {{0, 1, 2, 3}};
  // Grid triangle 0 = (a, b, c): in the unfolding b is on the wrong side of a -> c, yet the
  // chord's normal still has a positive part along M's normals at its corners.
  c.map.position = {onA(0.74, 0.02), onB(0.76, 0.16), onA(0.22, 0.22), onB(0.5, 0.3)};
  c.map.meshTriangle = {0, 1, 0, 1};
  return c;
}

bool contains(const std::vector<uint32_t>& triangles, uint32_t t) {
  return std::find(triangles.begin(), triangles.end(), t) != triangles.end();
}

TEST(UnfoldedFlips, CountATriangleTurnedOverAcrossACreaseThatTheChordTestPasses) {
  const Crease c = crease();
  const cubist::UnfoldedFlips unfolded = cubist::unfoldedFlips(c.mesh, c.grid, c.map);
  EXPECT_EQ(unfolded.measured, 2u);
  EXPECT_EQ(unfolded.flipped, std::vector<uint32_t>{0});
  EXPECT_FALSE(contains(cubist::flippedGridTriangles(c.mesh, c.grid, c.map), 0));
}

TEST(UnfoldedFlips, PassATriangleRightOnTheSurfaceThatTheChordTestCounts) {
  Crease c = crease();
  std::swap(c.map.position[1], c.map.position[2]);  // triangle 0 = (a, c, b): turned the right way
  std::swap(c.map.meshTriangle[1], c.map.meshTriangle[2]);
  const cubist::UnfoldedFlips unfolded = cubist::unfoldedFlips(c.mesh, c.grid, c.map);
  EXPECT_FALSE(contains(unfolded.flipped, 0));
  EXPECT_TRUE(contains(cubist::flippedGridTriangles(c.mesh, c.grid, c.map), 0));
}

TEST(UnfoldedFlips, LeaveOutCornersOnTrianglesMeetingAtAVertex) {
  Crease c = crease();
  c.mesh.positions.push_back(onA(2.0, 0.0));
  c.mesh.positions.push_back(onA(1.5, 1.0));
  c.mesh.triangles.push_back({1, 4, 5});  // meets triangle 1 at vertex 1 only
  c.map.meshTriangle[3] = 2;
  const cubist::UnfoldedFlips unfolded = cubist::unfoldedFlips(c.mesh, c.grid, c.map);
  EXPECT_EQ(unfolded.measured, 1u);  // triangle 1 (a, c, d), its corners on triangles 0 and 2, is left out
}

// The untangling on M opens it: afterwards nothing is flipped by either test.
TEST(UnfoldedFlips, UntanglingOnTheSurfaceOpensATriangleTurnedOverAcrossACrease) {
  Crease c = crease();
  const cubist::MapSamples before = c.map;
  const cubist::SurfaceUntangleResult r = cubist::untangleOnSurface(c.mesh, c.grid, c.map);
  std::printf("crease: %zu flipped either way before, %zu after (kept %d)\n", r.before, r.after, int(r.kept));
  EXPECT_EQ(r.before, 1u);
  EXPECT_TRUE(r.kept);
  EXPECT_EQ(r.after, 0u);
  EXPECT_TRUE(cubist::unfoldedFlips(c.mesh, c.grid, c.map).flipped.empty());
  EXPECT_TRUE(cubist::flippedGridTriangles(c.mesh, c.grid, c.map).empty());
  EXPECT_NE(c.map.position, before.position);

  // With every vertex held nothing moves, and nothing is kept.
  Crease held = crease();
  const cubist::SurfaceUntangleResult none =
      cubist::untangleOnSurface(held.mesh, held.grid, held.map, {}, std::vector<uint8_t>(4, 1));
  EXPECT_FALSE(none.kept);
  EXPECT_EQ(held.map.position, before.position);
}

}  // namespace
