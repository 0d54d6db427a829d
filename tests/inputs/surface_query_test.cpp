#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/polycube.h"
#include "off_reader.h"

namespace cubist {
namespace {

TriangleMesh bunny() { return test::readOff(std::string(CUBIST_CONTENT_DIR) + "/meshes/bunny-small.off"); }

double bruteForceDistance(const TriangleMesh& m, const glm::dvec3& p) {
  double best = 1e300;
  for (const auto& f : m.triangles) {
    const glm::dvec3 a = m.positions[f[0]], b = m.positions[f[1]], c = m.positions[f[2]];
    const glm::dvec3 w = closestPointBarycentric(p, a, b, c);
    best = std::min(best, glm::length(w.x * a + w.y * b + w.z * c - p));
  }
  return best;
}

TEST(SurfaceQuery, ClosestPointBarycentricRegions) {
  const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closestPointBarycentric({-1, -1, 3}, a, b, c), glm::dvec3(1, 0, 0));
  EXPECT_EQ(closestPointBarycentric({2, -0.5, 0}, a, b, c), glm::dvec3(0, 1, 0));
  EXPECT_EQ(closestPointBarycentric({-0.2, 5, 0}, a, b, c), glm::dvec3(0, 0, 1));
  const glm::dvec3 onEdge = closestPointBarycentric({0.5, -2, 1}, a, b, c);
  EXPECT_NEAR(onEdge.x, 0.5, 1e-12);
  EXPECT_NEAR(onEdge.y, 0.5, 1e-12);
  const glm::dvec3 hyp = closestPointBarycentric({1, 1, 0}, a, b, c);
  EXPECT_NEAR(hyp.y, 0.5, 1e-12);
  EXPECT_NEAR(hyp.z, 0.5, 1e-12);
  const glm::dvec3 inside = closestPointBarycentric({0.25, 0.25, -4}, a, b, c);
  EXPECT_NEAR(inside.x, 0.5, 1e-12);
  EXPECT_NEAR(inside.y, 0.25, 1e-12);
  EXPECT_NEAR(inside.z, 0.25, 1e-12);
}

TEST(SurfaceQuery, ClosestPointMatchesBruteForceOnBunny) {
  const TriangleMesh m = bunny();
  const SurfaceQuery query(m);
  const BoundingBox box = boundingBox(m.positions);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  for (int i = 0; i < 200; ++i) {
    const glm::dvec3 p = box.min + (box.max - box.min) * glm::dvec3(u(rng), u(rng), u(rng));
    const auto hit = query.closestPoint(p);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->distance, bruteForceDistance(m, p), 1e-9) << "sample " << i;
    const auto& f = m.triangles[hit->triangle];
    const glm::dvec3 q = hit->barycentric.x * m.positions[f[0]] + hit->barycentric.y * m.positions[f[1]] +
                         hit->barycentric.z * m.positions[f[2]];
    EXPECT_NEAR(glm::length(q - hit->point), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(p - hit->point), hit->distance, 1e-12);
  }
  EXPECT_FALSE(query.closestPoint(box.max + glm::dvec3(1.0), 0.1));
}

TEST(SurfaceQuery, RayHitsBunnyFromOutsideAndMisses) {
  const TriangleMesh m = bunny();
  SurfaceQuery original(m);
  const SurfaceQuery query(std::move(original));  // move-only owner keeps working after a move
  const BoundingBox box = boundingBox(m.positions);
  const glm::dvec3 centre = 0.5 * (box.min + box.max);
  const glm::dvec3 origin = centre + glm::dvec3(0, 0, 1);
  const auto hit = query.intersect(origin, glm::dvec3(0, 0, -1));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x, centre.x, 1e-6);
  EXPECT_NEAR(hit->point.y, centre.y, 1e-6);
  EXPECT_NEAR(hit->t, origin.z - hit->point.z, 1e-5);
  EXPECT_LT(hit->point.z, box.max.z + 1e-9);
  EXPECT_GT(hit->geometricNormal.z, 0.0);  // the front of a CCW-outward mesh faces the ray origin
  EXPECT_FALSE(query.intersect(origin, glm::dvec3(0, 0, 1)));
  EXPECT_FALSE(query.intersect(origin, glm::dvec3(0, 0, -1), 0.0, 0.5));
}

// A grid of quads whose corners jump up and down, so that each quad's two diagonals give two
// different surfaces.
QuadMesh crumpledGrid(int size) {
  QuadMesh grid;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> height(-0.4, 0.4);
  for (int i = 0; i <= size; ++i)
    for (int j = 0; j <= size; ++j) grid.positions.push_back({double(i), double(j), height(rng)});
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j) {
      const uint32_t a = uint32_t(i * (size + 1) + j);
      grid.quads.push_back({a, a + uint32_t(size + 1), a + uint32_t(size + 2), a + 1});
    }
  return grid;
}

TEST(SurfaceQuery, QuadsAnswerAsTheirTriangulation) {
  const QuadMesh grid = crumpledGrid(12);
  const SurfaceQuery onQuads(grid, BvhQuality::quick);
  const SurfaceQuery onTriangles(triangulate(grid));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> across(-0.5, 12.5), above(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const glm::dvec3 p(across(rng), across(rng), above(rng));
    const auto a = onQuads.closestPoint(p), b = onTriangles.closestPoint(p);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(a->distance, b->distance, 1e-12) << "sample " << i;
    EXPECT_NEAR(a->distance, bruteForceDistance(onQuads.mesh(), p), 1e-12) << "sample " << i;
    const glm::dvec3 origin(across(rng), across(rng), 2.0);
    const auto hitQuads = onQuads.intersect(origin, glm::dvec3(0, 0, -1));
    const auto hitTriangles = onTriangles.intersect(origin, glm::dvec3(0, 0, -1));
    ASSERT_EQ(bool(hitQuads), bool(hitTriangles)) << "ray " << i;
    if (!hitQuads) continue;
    EXPECT_EQ(hitQuads->triangle, hitTriangles->triangle) << "ray " << i;
    EXPECT_NEAR(hitQuads->t, hitTriangles->t, 1e-5) << "ray " << i;
    EXPECT_NEAR(glm::distance(hitQuads->point, hitTriangles->point), 0.0, 1e-5) << "ray " << i;
    EXPECT_NEAR(glm::dot(hitQuads->geometricNormal, hitTriangles->geometricNormal), 1.0, 1e-9) << "ray " << i;
  }
}

}  // namespace
}  // namespace cubist
