#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include <glm/geometric.hpp>

#include "cubist/baker/map/disc_map.h"
#include "cubist/engine/mesh.h"

namespace {

using cubist::TriangleMesh;

// An icosahedron refined `levels` times and pushed onto the unit sphere.
TriangleMesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoints.try_emplace({key.first, key.second}, 0);
      if (inserted) {
        it->second = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
      }
      return it->second;
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& f : m.triangles) {
      const uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  for (auto& p : m.positions) p = glm::normalize(p);
  return m;
}

// The boundary of a set of triangles, as one ordered loop with the patch on its left.
std::vector<uint32_t> boundaryLoop(const std::vector<std::array<uint32_t, 3>>& triangles) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& t : triangles)
    for (int c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
  std::map<uint32_t, uint32_t> next;
  for (const auto& [edge, count] : directed)
    if (!directed.count({edge.second, edge.first})) next[edge.first] = edge.second;
  std::vector<uint32_t> loop;
  if (next.empty()) return loop;
  uint32_t v = next.begin()->first;
  do {
    loop.push_back(v);
    v = next.at(v);
  } while (v != loop.front());
  EXPECT_EQ(loop.size(), next.size()) << "expected a single boundary loop";
  return loop;
}

TEST(DiscMap, HemisphereIsEmbeddedWithoutFlips) {
  const TriangleMesh sphere = icosphere(4);
  std::vector<std::array<uint32_t, 3>> upper;
  for (const auto& t : sphere.triangles) {
    const glm::dvec3 c = (sphere.positions[t[0]] + sphere.positions[t[1]] + sphere.positions[t[2]]) / 3.0;
    if (c.z > 0.0) upper.push_back(t);
  }
  const auto loop = boundaryLoop(upper);
  ASSERT_GT(loop.size(), 20u);
  const auto boundaryUv = cubist::circleBoundary(sphere.positions, loop);
  const auto uv = cubist::harmonicDiscMap(sphere.positions, upper, loop, boundaryUv);
  EXPECT_EQ(cubist::countFlippedTriangles(uv, upper), 0u);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    EXPECT_NEAR(glm::length(uv[loop[i]]), 1.0, 1e-12);
  }
  // The pole lands near the centre: the hemisphere is symmetric about its axis.
  std::size_t pole = 0;
  for (std::size_t v = 0; v < sphere.positions.size(); ++v)
    if (sphere.positions[v].z > sphere.positions[pole].z) pole = v;
  EXPECT_LT(glm::length(uv[pole]), 0.05);
}

TEST(DiscMap, SphereMinusOneTriangleStaysFlipFree) {
  // The extreme case: a closed sphere opened at a single triangle.
  const TriangleMesh sphere = icosphere(3);
  std::vector<std::array<uint32_t, 3>> patch(sphere.triangles.begin() + 1, sphere.triangles.end());
  const auto loop = boundaryLoop(patch);
  ASSERT_EQ(loop.size(), 3u);
  const auto uv = cubist::harmonicDiscMap(sphere.positions, patch, loop,
                                          cubist::circleBoundary(sphere.positions, loop));
  EXPECT_EQ(cubist::countFlippedTriangles(uv, patch), 0u);
}

TEST(DiscMap, AnchorsLandAtTheirAngles) {
  const TriangleMesh sphere = icosphere(3);
  std::vector<std::array<uint32_t, 3>> upper;
  for (const auto& t : sphere.triangles)
    if (sphere.positions[t[0]].z + sphere.positions[t[1]].z + sphere.positions[t[2]].z > 0.0)
      upper.push_back(t);
  const auto loop = boundaryLoop(upper);
  const std::vector<cubist::DiscBoundaryAnchor> anchors = {
      {0, 0.3}, {loop.size() / 3, 2.0}, {2 * loop.size() / 3, 4.0}};
  const auto boundaryUv = cubist::circleBoundary(sphere.positions, loop, anchors);
  for (const auto& anchor : anchors) {
    EXPECT_NEAR(boundaryUv[anchor.boundaryIndex].x, std::cos(anchor.angle), 1e-12);
    EXPECT_NEAR(boundaryUv[anchor.boundaryIndex].y, std::sin(anchor.angle), 1e-12);
  }
  // Angles increase monotonically around the loop (no vertex placed backwards).
  double previous = std::atan2(boundaryUv[0].y, boundaryUv[0].x);
  double turned = 0.0;
  for (std::size_t i = 1; i <= loop.size(); ++i) {
    const glm::dvec2 p = boundaryUv[i % loop.size()];
    double step = std::atan2(p.y, p.x) - previous;
    if (step < 0) step += 2 * std::numbers::pi;
    EXPECT_GT(step, 0.0);
    turned += step;
    previous = std::atan2(p.y, p.x);
  }
  EXPECT_NEAR(turned, 2 * std::numbers::pi, 1e-9);
  const auto uv = cubist::harmonicDiscMap(sphere.positions, upper, loop, boundaryUv);
  EXPECT_EQ(cubist::countFlippedTriangles(uv, upper), 0u);
}

// The spread of the map's area ratio (3D over disc area, both normalised by their totals):
// the 95th percentile over the 5th, over the triangles.
double areaRatioSpread(const TriangleMesh& mesh, const std::vector<std::array<uint32_t, 3>>& triangles,
                       const std::vector<glm::dvec2>& uv) {
  std::vector<double> ratio;
  double total3 = 0.0, totalUv = 0.0;
  for (const auto& t : triangles) {
    total3 += cubist::triangleArea(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
    const glm::dvec2 a = uv[t[1]] - uv[t[0]], b = uv[t[2]] - uv[t[0]];
    totalUv += 0.5 * (a.x * b.y - a.y * b.x);
  }
  for (const auto& t : triangles) {
    const glm::dvec2 a = uv[t[1]] - uv[t[0]], b = uv[t[2]] - uv[t[0]];
    const double areaUv = 0.5 * (a.x * b.y - a.y * b.x) / totalUv;
    ratio.push_back(cubist::triangleArea(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]) / total3 / areaUv);
  }
  std::sort(ratio.begin(), ratio.end());
  return ratio[ratio.size() * 95 / 100] / ratio[ratio.size() * 5 / 100];
}

// Stretch minimisation on a sphere opened at a small hole, which a mean-value map squeezes
// into the middle of the disc: the reweighted maps spread the area far more evenly, and each
// is still an embedding.
TEST(DiscMap, StretchMinimisationEvensOutAreaAndStaysEmbedded) {
  const TriangleMesh sphere = icosphere(4);
  std::vector<std::array<uint32_t, 3>> patch;
  for (const auto& t : sphere.triangles) {
    const glm::dvec3 c = (sphere.positions[t[0]] + sphere.positions[t[1]] + sphere.positions[t[2]]) / 3.0;
    if (c.z > -0.85) patch.push_back(t);
  }
  const auto loop = boundaryLoop(patch);
  const auto boundaryUv = cubist::circleBoundary(sphere.positions, loop);
  const auto meanValue = cubist::harmonicDiscMap(sphere.positions, patch, loop, boundaryUv);
  cubist::DiscMapOptions options;
  options.stretchIterations = 10;
  const auto stretched = cubist::harmonicDiscMap(sphere.positions, patch, loop, boundaryUv, options);
  EXPECT_EQ(cubist::countFlippedTriangles(meanValue, patch), 0u);
  EXPECT_EQ(cubist::countFlippedTriangles(stretched, patch), 0u);
  for (std::size_t i = 0; i < loop.size(); ++i) EXPECT_EQ(stretched[loop[i]], boundaryUv[i]);
  const double before = areaRatioSpread(sphere, patch, meanValue), after = areaRatioSpread(sphere, patch, stretched);
  std::printf("area ratio spread (95th / 5th percentile): mean-value %.2f, stretch-minimised %.2f\n", before, after);
  EXPECT_LT(after, 0.5 * before);
}

}  // namespace
