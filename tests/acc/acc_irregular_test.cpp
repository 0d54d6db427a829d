// Gregory (irregular) faces: distance to the exact limit, derivatives, NaN-freedom, and the
// refusal of meshes the construction cannot handle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/geometric.hpp>

#include "acc_reference.h"
#include "cubist/engine/acc_patches.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// Max over Gregory faces and a 9x9 (u,v) grid of |ACC(u,v) - limit(u,v)| / bbox diagonal:
// the parametric distance, an upper bound of the distance between the two surfaces.
double maxGregoryDistance(const QuadMesh& mesh, const AccPatches& patches) {
  const acc_test::LimitSurface limit(mesh);
  double worst = 0.0;
  constexpr int kSteps = 8;
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    if (patches.patches[f].kind != AccPatchKind::Gregory) continue;
    for (int i = 0; i <= kSteps; ++i) {
      for (int j = 0; j <= kSteps; ++j) {
        const float u = static_cast<float>(i) / kSteps;
        const float v = static_cast<float>(j) / kSteps;
        const glm::dvec3 p(evaluate(patches, f, u, v).position);
        worst = std::max(worst, glm::distance(p, limit.evaluate(f, u, v).position));
      }
    }
  }
  return worst / acc_test::bboxDiagonal(mesh);
}

std::map<uint32_t, int> valenceHistogram(const AccPatches& patches) {
  std::map<uint32_t, int> histogram;
  for (uint32_t n : patches.valences) ++histogram[n];
  return histogram;
}

// The distance is ACC-2's own approximation error (OpenSubdiv's Gregory end caps on the
// unrefined mesh measure the same, see MatchesOpenSubdivGregoryBasis). Measured maxima, of
// the bbox diagonal: cube 1.23%, subdivided cube (2 levels) 0.34%, tripod (split 3) 0.73%,
// bunny polycube 0.77%.
// Corners are exact (limit positions); the error peaks inside the patches.
TEST(AccGregory, CubeCloseToLimit) {
  const QuadMesh mesh = acc_test::cubeMesh();
  const AccPatches patches = buildAccPatches(mesh);
  EXPECT_EQ(valenceHistogram(patches), (std::map<uint32_t, int>{{3u, 8}}));
  EXPECT_LT(maxGregoryDistance(mesh, patches), 0.015);
}

TEST(AccGregory, SubdividedCubeCloseToLimit) {
  const QuadMesh mesh = acc_test::subdivide(acc_test::cubeMesh(), 2);
  EXPECT_LT(maxGregoryDistance(mesh, buildAccPatches(mesh)), 0.005);
}

// A real base mesh (content/bunny-small.polycube.json, 200 quads, valences 3:71 4:77 5:45
// 6:9). Measured 0.77%.
TEST(AccGregory, BunnyPolycubeCloseToLimit) {
  const QuadMesh mesh = acc_test::bunnyPolycubeMesh();
  const AccPatches patches = buildAccPatches(mesh);
  const auto histogram = valenceHistogram(patches);
  for (uint32_t n : {3u, 5u, 6u}) EXPECT_GT(histogram.count(n), 0u) << "valence " << n;
  EXPECT_LT(maxGregoryDistance(mesh, patches), 0.01);
}

TEST(AccGregory, TripodCloseToLimit) {
  const QuadMesh mesh = acc_test::tripodMesh(3);
  const AccPatches patches = buildAccPatches(mesh);
  const auto histogram = valenceHistogram(patches);
  for (uint32_t n : {3u, 4u, 5u, 6u}) EXPECT_GT(histogram.count(n), 0u) << "valence " << n;
  EXPECT_LT(maxGregoryDistance(mesh, patches), 0.01);
}

// An independent implementation of ACC-2: OpenSubdiv's Gregory-basis end caps on the base
// level. Positions agree up to float rounding (measured <= 1.2e-7 of the diagonal); a wrong
// twist, tangent scale or weight would show at 1e-3. OpenSubdiv's own Gregory partials leave
// out the derivatives of the rational weights (they differ from its finite differences by
// ~1e-2), so the partials are checked against central differences of its positions
// (measured <= 2.4e-7 of the diagonal).
TEST(AccGregory, MatchesOpenSubdivGregoryBasis) {
  for (const QuadMesh& mesh : {acc_test::cubeMesh(), acc_test::tripodMesh(1),
                               acc_test::tripodMesh(3)}) {
    const AccPatches patches = buildAccPatches(mesh);
    const acc_test::LimitSurface osdGregory(mesh, 0);
    const double diagonal = acc_test::bboxDiagonal(mesh);
    constexpr double h = 1e-5;
    double position = 0.0;
    double partials = 0.0;
    for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
      if (patches.patches[f].kind != AccPatchKind::Gregory) continue;
      for (float u : {0.0f, 0.1f, 0.25f, 0.5f, 0.7f, 0.95f, 1.0f}) {
        for (float v : {0.0f, 0.05f, 0.3f, 0.5f, 0.75f, 0.9f, 1.0f}) {
          const AccSample a = evaluate(patches, f, u, v);
          const auto at = [&](double du, double dv) {
            return osdGregory.evaluate(f, double(u) + du, double(v) + dv).position;
          };
          position = std::max(position, glm::distance(glm::dvec3(a.position), at(0.0, 0.0)));
          if (u == 0.0f || u == 1.0f || v == 0.0f || v == 1.0f) continue;
          const glm::dvec3 fdU = (at(h, 0.0) - at(-h, 0.0)) / (2.0 * h);
          const glm::dvec3 fdV = (at(0.0, h) - at(0.0, -h)) / (2.0 * h);
          partials = std::max({partials, glm::distance(glm::dvec3(a.du), fdU),
                               glm::distance(glm::dvec3(a.dv), fdV)});
        }
      }
    }
    EXPECT_LT(position / diagonal, 1e-6);
    EXPECT_LT(partials / diagonal, 1e-5);
  }
}

// Corners interpolate the limit position exactly; it is what every face there stores.
TEST(AccGregory, CornersAreLimitPositions) {
  const QuadMesh mesh = acc_test::tripodMesh(1);
  const AccPatches patches = buildAccPatches(mesh);
  const acc_test::LimitSurface limit(mesh);
  const double diagonal = acc_test::bboxDiagonal(mesh);
  const glm::vec2 corners[4] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    for (const auto& c : corners) {
      const glm::dvec3 p(evaluate(patches, f, c.x, c.y).position);
      EXPECT_LT(glm::distance(p, limit.evaluate(f, c.x, c.y).position) / diagonal, 1e-6);
    }
  }
}

// The analytic partials (including the derivatives of Gregory's rational weights) against
// central differences.
TEST(AccGregory, PartialsMatchFiniteDifferences) {
  const QuadMesh mesh = acc_test::tripodMesh(1);
  const AccPatches patches = buildAccPatches(mesh);
  constexpr float h = 1.0f / 512.0f;
  double worst = 0.0;
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    for (float u : {0.05f, 0.2f, 0.5f, 0.9f}) {
      for (float v : {0.03f, 0.35f, 0.6f, 0.92f}) {
        const AccSample s = evaluate(patches, f, u, v);
        const glm::vec3 fdU = (evaluate(patches, f, u + h, v).position -
                               evaluate(patches, f, u - h, v).position) / (2.0f * h);
        const glm::vec3 fdV = (evaluate(patches, f, u, v + h).position -
                               evaluate(patches, f, u, v - h).position) / (2.0f * h);
        worst = std::max({worst, double(glm::distance(fdU, s.du) / glm::length(s.du)),
                          double(glm::distance(fdV, s.dv) / glm::length(s.dv))});
      }
    }
  }
  EXPECT_LT(worst, 2e-3);  // measured 1.1e-4, float rounding over 2h
}

bool allFinite(const glm::vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void expectFiniteEverywhere(const QuadMesh& mesh) {
  const AccPatches patches = buildAccPatches(mesh);
  std::vector<float> ts;
  for (int i = 0; i <= 32; ++i) ts.push_back(static_cast<float>(i) / 32.0f);
  for (float t : {1e-30f, 1e-12f, 1e-7f, 1.0f - 1e-7f, std::nextafter(1.0f, 0.0f)}) {
    ts.push_back(t);
  }
  int bad = 0;
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    for (float u : ts) {
      for (float v : ts) {
        const AccSample s = evaluate(patches, f, u, v);
        const bool ok = allFinite(s.position) && allFinite(s.du) && allFinite(s.dv) &&
                        allFinite(s.normal) && std::abs(glm::length(s.normal) - 1.0f) < 1e-5f;
        if (!ok) ++bad;
      }
    }
  }
  EXPECT_EQ(bad, 0);
}

// A dense grid, the corners themselves and points a hair away from them (where Gregory's
// weights are 0/0 or nearly so), on meshes with valences 3, 5 and 6.
TEST(AccGregory, NoNaNsOnValence56Meshes) {
  for (const QuadMesh& mesh : {acc_test::tripodMesh(2), acc_test::bunnyPolycubeMesh()}) {
    expectFiniteEverywhere(mesh);
  }
}

TEST(AccInput, OpenMeshIsRefused) {
  QuadMesh mesh = acc_test::cubeMesh();
  mesh.quads.pop_back();
  EXPECT_THROW(buildAccPatches(mesh), InputError);
}

TEST(AccInput, FlippedQuadIsRefused) {
  QuadMesh mesh = acc_test::cubeMesh();
  std::swap(mesh.quads[0][1], mesh.quads[0][3]);
  EXPECT_THROW(buildAccPatches(mesh), InputError);
}

TEST(AccInput, BadIndicesAreRefused) {
  QuadMesh mesh = acc_test::cubeMesh();
  mesh.quads[2][1] = 99;
  EXPECT_THROW(buildAccPatches(mesh), InputError);
  mesh = acc_test::cubeMesh();
  mesh.quads[2][1] = mesh.quads[2][0];
  EXPECT_THROW(buildAccPatches(mesh), InputError);
}

}  // namespace
}  // namespace cubist
