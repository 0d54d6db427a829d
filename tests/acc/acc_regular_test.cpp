// Regular faces are the exact Catmull-Clark limit: compared with OpenSubdiv's limit surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "acc_reference.h"
#include "cubist/engine/acc_patches.h"

namespace cubist {
namespace {

using acc_test::LimitSurface;

struct RegularError {
  double position = 0.0;   // max |ACC - limit| / bbox diagonal
  double partials = 0.0;   // max |dACC - dlimit| / bbox diagonal
  double normalAngle = 0.0;
  int faces = 0;
};

RegularError compareRegular(const QuadMesh& mesh, const AccPatches& patches) {
  const LimitSurface limit(mesh);
  const double diagonal = acc_test::bboxDiagonal(mesh);
  RegularError e;
  constexpr int kSteps = 6;
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    if (patches.patches[f].kind != AccPatchKind::Regular) continue;
    ++e.faces;
    for (int i = 0; i <= kSteps; ++i) {
      for (int j = 0; j <= kSteps; ++j) {
        const float u = static_cast<float>(i) / kSteps;
        const float v = static_cast<float>(j) / kSteps;
        const AccSample a = evaluate(patches, f, u, v);
        const auto s = limit.evaluate(f, u, v);
        e.position = std::max(e.position, glm::distance(glm::dvec3(a.position), s.position));
        e.partials = std::max({e.partials, glm::distance(glm::dvec3(a.du), s.du),
                               glm::distance(glm::dvec3(a.dv), s.dv)});
        e.normalAngle = std::max(e.normalAngle, acc_test::angleBetween(
                                                    glm::cross(s.du, s.dv), a.normal));
      }
    }
  }
  e.position /= diagonal;
  e.partials /= diagonal;
  return e;
}

// Measured (GCC 12, Release), relative to the bbox diagonal: torus 1.1e-7 position,
// 1.9e-7 partials, 1.5e-6 rad normals; subdivided cube 8.5e-8, 1.4e-7, 1.2e-6 rad. That is
// float rounding: the patches are the exact limit.
TEST(AccRegular, TorusMatchesOpenSubdivLimit) {
  const QuadMesh mesh = acc_test::torusMesh(12, 9);
  const AccPatches patches = buildAccPatches(mesh);
  const RegularError e = compareRegular(mesh, patches);
  EXPECT_EQ(e.faces, static_cast<int>(mesh.quads.size()));
  EXPECT_LT(e.position, 1e-6);
  EXPECT_LT(e.partials, 1e-5);
  EXPECT_LT(e.normalAngle, 1e-5);
}

TEST(AccRegular, SubdividedCubeRegularFacesMatchOpenSubdivLimit) {
  const QuadMesh mesh = acc_test::subdivide(acc_test::cubeMesh(), 2);
  const AccPatches patches = buildAccPatches(mesh);
  const RegularError e = compareRegular(mesh, patches);
  // 6 x 16 quads, of which the 3 at each of the 8 corners touch a valence-3 vertex.
  EXPECT_EQ(mesh.quads.size(), 96u);
  EXPECT_EQ(e.faces, 96 - 24);
  EXPECT_LT(e.position, 1e-6);
  EXPECT_LT(e.partials, 1e-5);
  EXPECT_LT(e.normalAngle, 1e-5);
}

// ACC-2's Gregory construction, applied where every corner has valence 4, must collapse
// Fp = Fm onto the B-spline's Bezier interior points (this pins the twist terms' signs).
TEST(AccRegular, GregoryConstructionReproducesRegularPatches) {
  const QuadMesh mesh = acc_test::torusMesh(10, 7);
  const AccPatches regular = buildAccPatches(mesh);
  const AccPatches gregory = buildAccPatches(mesh, {.gregoryEverywhere = true});
  ASSERT_EQ(gregory.patches[0].kind, AccPatchKind::Gregory);
  const double diagonal = acc_test::bboxDiagonal(mesh);
  double maxError = 0.0;
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    for (float u : {0.0f, 0.15f, 0.5f, 0.8f, 1.0f}) {
      for (float v : {0.0f, 0.3f, 0.5f, 0.95f, 1.0f}) {
        const AccSample a = evaluate(regular, f, u, v);
        const AccSample b = evaluate(gregory, f, u, v);
        maxError = std::max({maxError, double(glm::distance(a.position, b.position)),
                             double(glm::distance(a.du, b.du)),
                             double(glm::distance(a.dv, b.dv))});
      }
    }
  }
  EXPECT_LT(maxError / diagonal, 1e-6);  // measured 1.8e-7
}

}  // namespace
}  // namespace cubist
