// Harmonic fields and tunnel loops on meshes of known genus: a parametric torus, rounded
// slabs with holes in a row, in a grid and in a ring, the sample 3holes mesh, and a genus-0
// bunny as the control.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/strokes/tunnel_loops.h"
#include "cubist/engine/error.h"
#include "generated_meshes.h"

namespace {

using namespace cubist;
const std::filesystem::path kContent = CUBIST_CONTENT_DIR;

uint32_t nearest(const TriangleMesh& m, const glm::dvec3& p) {
  uint32_t best = 0;
  for (uint32_t v = 1; v < m.positions.size(); ++v)
    if (glm::length(m.positions[v] - p) < glm::length(m.positions[best] - p)) best = v;
  return best;
}

TEST(HarmonicField, HoldsTheMaximumPrincipleOnATorus) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 64, 24);
  const uint32_t a = nearest(torus, {-1.35, 0, 0}), b = nearest(torus, {1.35, 0, 0});
  const std::vector<double> f = harmonicField(torus, a, b);
  EXPECT_EQ(f[a], 0.0);
  EXPECT_EQ(f[b], 1.0);
  for (std::size_t v = 0; v < f.size(); ++v)
    if (v != a && v != b) {
      EXPECT_GT(f[v], 0.0);
      EXPECT_LT(f[v], 1.0);
    }
  // Symmetric under z -> -z: the two arms of the ring see the same field.
  EXPECT_NEAR(f[nearest(torus, {0, 0, 1.35})], f[nearest(torus, {0, 0, -1.35})], 1e-6);
}

TEST(LevelSetGraph, CountsOneCyclePerHandle) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 64, 24);
  const std::vector<double> f =
      harmonicField(torus, nearest(torus, {-1.35, 0, 0}), nearest(torus, {1.35, 0, 0}));
  EXPECT_EQ(LevelSetGraph(torus, f, 128).cycleCount(), 1);

  const LoadedMesh bunny = loadMesh(kContent / "meshes" / "bunny-small.off");
  const auto& m = bunny.mesh;
  const BoundingBox box = boundingBox(m.positions);
  const std::vector<double> g = harmonicField(m, nearest(m, box.min), nearest(m, box.max));
  EXPECT_EQ(LevelSetGraph(m, g, 128).cycleCount(), 0);

  const LoadedMesh holes = loadMesh(kContent / "meshes" / "3holes.off");
  const std::vector<double> h =
      harmonicField(holes.mesh, nearest(holes.mesh, {0, 0.5, 0.65}), nearest(holes.mesh, {1, 0.5, 0.65}));
  EXPECT_EQ(LevelSetGraph(holes.mesh, h, 128).cycleCount(), 3);
}

TEST(TunnelLoops, TorusLoopGoesOnceAroundTheTube) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 64, 24);
  // Eight cubes around an empty one, in the torus's xz plane.
  const Polycube ring = parsePolycube(R"({"format": "cubist-polycube", "version": 1, "cell_size": 0.9,
      "origin": [-1.35, -0.45, -1.35], "cells": [[0,0,0], [1,0,0], [2,0,0], [0,0,1], [2,0,1],
      [0,0,2], [1,0,2], [2,0,2]]})", "ring");
  const TriangleMesh ringSurface = refineTriangles(triangulate(buildPolycubeSurface(ring, "ring").mesh), 8);
  const auto loops = findTunnelLoops({&torus, nearest(torus, {-1.35, 0, 0}), nearest(torus, {1.35, 0, 0})},
                                     {&ringSurface, nearest(ringSurface, {-1.35, 0, 0}), nearest(ringSurface, {1.35, 0, 0})},
                                     1);
  ASSERT_EQ(loops.size(), 1u);
  // Every point of the mesh's loop is on the tube around one point of the core circle.
  const LevelContour& loop = loops[0].mesh;
  glm::dvec3 core(0.0);
  for (const glm::dvec3& p : loop.points) core += glm::normalize(glm::dvec3(p.x, 0, p.z));
  core = glm::normalize(core);
  for (const glm::dvec3& p : loop.points) EXPECT_LT(glm::length(p - core), 0.36 + 0.02);
  EXPECT_NEAR(loop.length, 2.0 * std::numbers::pi * 0.35, 0.05);
  // On the ring polycube the loop is a square around one bar (side 0.9).
  EXPECT_NEAR(loops[0].polycube.length, 4 * 0.9, 0.05);
  // Both loops lie on the same arm of the ring.
  EXPECT_GT(glm::dot(loops[0].mesh.centroid, loops[0].polycube.centroid), 0.0);
  // Higher field on the left of the loop, seen from outside: the loop's direction crossed
  // with the outward normal points down the field, toward the first control point (-x).
  const glm::dvec3 d = loop.points[1] - loop.points[0];
  const glm::dvec3 outward = glm::normalize(loop.points[0] - core);
  EXPECT_LT(glm::cross(d, outward).x, 0.0);
}

TEST(TunnelLoops, DoubleTorusAndThreeHolesGiveMatchedLoopsInFieldOrder) {
  const Polycube slab = parsePolycube(test::slabWithHolesJson(2, 1, 0.5, {0, 0, 0}), "slab");
  const TriangleMesh rounded = test::roundedPolycubeMesh(slab, 3, 20);
  const TriangleMesh slabSurface = refineTriangles(triangulate(buildPolycubeSurface(slab, "slab").mesh), 8);
  const glm::dvec3 left(0, 0.75, 0.25), right(2.5, 0.75, 0.25);
  const auto loops = findTunnelLoops({&rounded, nearest(rounded, left), nearest(rounded, right)},
                                     {&slabSurface, nearest(slabSurface, left), nearest(slabSurface, right)}, 2);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_LT(loops[0].mesh.level, loops[1].mesh.level);
  EXPECT_LT(loops[0].polycube.centroid.x, loops[1].polycube.centroid.x);
  for (const auto& pair : loops) EXPECT_LT(glm::length(pair.mesh.centroid - pair.polycube.centroid), 0.5);

  const LoadedMesh holes = loadMesh(kContent / "meshes" / "3holes.off");
  const Polycube p = readPolycube(kContent / "3holes.polycube.json");
  const TriangleMesh pSurface = refineTriangles(triangulate(buildPolycubeSurface(p, "3holes").mesh), 8);
  const auto three = findTunnelLoops(
      {&holes.mesh, nearest(holes.mesh, {0, 0.5, 0.65}), nearest(holes.mesh, {1, 0.5, 0.65})},
      {&pSurface, nearest(pSurface, {0.0625, 0.5, 0.65}), nearest(pSurface, {0.9375, 0.5, 0.65})}, 3);
  ASSERT_EQ(three.size(), 3u);
  for (std::size_t t = 0; t < 3; ++t) {
    // Each loop is around a bar beside hole t (holes at x = 0.25, 0.5, 0.75).
    EXPECT_NEAR(three[t].mesh.centroid.x, 0.25 * double(t + 1), 0.08);
    EXPECT_NEAR(three[t].polycube.centroid.x, 0.25 * double(t + 1), 0.08);
    EXPECT_NEAR(three[t].mesh.centroid.y, three[t].polycube.centroid.y, 0.1);
  }
}

TEST(TunnelLoops, TooFewTunnelsForTheGenusIsAnError) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 64, 24);
  const TunnelLoopInput side{&torus, nearest(torus, {-1.35, 0, 0}), nearest(torus, {1.35, 0, 0})};
  try {
    findTunnelLoops(side, side, 2, {.initialLevels = 64, .maxLevels = 256, .pointsPerLoop = 32});
    FAIL() << "a torus was taken for genus 2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shows 1 tunnels on the mesh but its genus is 2"), std::string::npos) << e.what();
  }
}

// Tunnels side by side across the field (same x, the control points at the x ends): the
// loops pair up by place whatever their field values, on a 2 x 2 grid of holes (genus 4)
// and a ring of 8 (genus 8). The mesh is the slab rounded off and, to show that only
// places matter, shifted and scaled against its polycube.
void expectMatchedByPlace(const std::vector<glm::ivec2>& holes, int size) {
  const double cell = 0.5;
  const Polycube slab = parsePolycube(test::slabWithHoleCellsJson(size, size, 1, cell, holes), "slab");
  TriangleMesh rounded = test::roundedPolycubeMesh(slab, 2, 12);
  const glm::dvec3 shift(0.3, -0.2, 0.1);
  for (glm::dvec3& p : rounded.positions) p = 1.2 * p + shift;
  const TriangleMesh slabSurface = refineTriangles(triangulate(buildPolycubeSurface(slab, "slab").mesh), 4);
  const double side = cell * size;
  const glm::dvec3 left(0, 0.5 * side, 0.5 * cell), right(side, 0.5 * side, 0.5 * cell);
  const auto loops = findTunnelLoops({&rounded, nearest(rounded, 1.2 * left + shift), nearest(rounded, 1.2 * right + shift)},
                                     {&slabSurface, nearest(slabSurface, left), nearest(slabSurface, right)},
                                     int(holes.size()));
  ASSERT_EQ(loops.size(), holes.size());
  int sideBySide = 0;
  for (std::size_t t = 0; t < loops.size(); ++t) {
    // The mesh's loop is around the bar that the polycube's is around: within a fifth of a cell.
    const glm::dvec3 expected = 1.2 * loops[t].polycube.centroid + shift;
    std::printf("tunnel %zu: field %.3f on P, %.3f on M; M's loop %.4f from P's\n", t + 1, loops[t].polycube.level,
                loops[t].mesh.level, glm::length(loops[t].mesh.centroid - expected));
    EXPECT_LT(glm::length(loops[t].mesh.centroid - expected), 0.2 * 1.2 * cell) << "tunnel " << t + 1;
    for (std::size_t u = 0; u < t; ++u)
      sideBySide += std::abs(loops[t].polycube.level - loops[u].polycube.level) < 0.01 ? 1 : 0;
  }
  EXPECT_GE(sideBySide, int(holes.size()) / 2) << "the layout has too few tunnels side by side";
}

TEST(TunnelLoops, AGridOfHolesSideBySideMatchesByPlace) {
  int size = 0;
  const std::vector<glm::ivec2> holes = test::gridOfHoles(size);
  expectMatchedByPlace(holes, size);
}

TEST(TunnelLoops, ARingOfEightHolesMatchesByPlace) {
  int size = 0;
  const std::vector<glm::ivec2> holes = test::ringOfHoles(8, size);
  expectMatchedByPlace(holes, size);
}

TEST(TunnelLoops, MatchErrorsNameTheTunnels) {
  LevelContour a, b;
  a.level = 0.5;
  a.centroid = {0, 0, 0};
  b.level = 0.5;  // side by side: the same field value, another place
  b.centroid = {0, 1, 0};
  const LoopAlignment same;
  EXPECT_NO_THROW(checkTunnelMatch({a, b}, {a, b}, same));
  LevelContour later = b;
  later.level = 0.2;  // the field meets the tunnels in another order on the mesh: no matter
  EXPECT_NO_THROW(checkTunnelMatch({a, later}, {a, b}, same));
  try {
    checkTunnelMatch({a, b}, {a}, same);
    FAIL() << "different tunnel counts were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the mesh shows 2 tunnels"), std::string::npos) << e.what();
  }
  try {
    checkTunnelMatch({a, b}, {b, a}, same);
    FAIL() << "loops at each other's places were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tunnel 1 (the loop at (0, 0, 0) on the mesh, (0, 1, 0) on the polycube) "
                                         "is nearer to tunnel 2's loop"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("move the control points"), std::string::npos) << e.what();
  }
  try {
    checkTunnelMatch({a, b}, {b, a}, same, false);
    FAIL() << "loops at each other's places were accepted";
  } catch (const InputError& e) {
    // Points nobody gave are never to be moved: the message says how to give them instead.
    EXPECT_EQ(std::string(e.what()).find("move the control points"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--polycube-only"), std::string::npos) << e.what();
  }
  // The polycube's box laid onto the mesh's: a polycube twice the size, moved, matches.
  LoopAlignment scaled = LoopAlignment::between({{10, 10, 10}, {12, 12, 12}}, {{0, 0, 0}, {1, 1, 1}});
  LevelContour pa = a, pb = b;
  pa.centroid = {10, 10, 10};
  pb.centroid = {10, 12, 10};
  EXPECT_NO_THROW(checkTunnelMatch({a, b}, {pa, pb}, scaled));
  EXPECT_NEAR(loopDistance(b, pb, scaled), 0.0, 1e-12);
}

TEST(TunnelLoops, StrokePointsStartAtTheObliqueExtremeAndSpanTheLoop) {
  LevelContour square;
  for (const glm::dvec3& p : {glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 1, 1), glm::dvec3(0, 0, 1)})
    square.points.push_back(p);
  square.length = 4.0;
  const auto points = loopStrokePoints(square, 8);
  ASSERT_EQ(points.size(), 8u);
  EXPECT_NEAR(glm::length(points[0] - glm::dvec3(0, 1, 1)), 0.0, 1e-12);  // the corner farthest along (.31,.53,.79)
  EXPECT_NEAR(glm::length(points[2] - glm::dvec3(0, 0, 1)), 0.0, 1e-12);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(glm::length(points[(i + 1) % 8] - points[i]), 0.5, 1e-12);
}

}  // namespace
