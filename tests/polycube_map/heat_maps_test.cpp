// The heat maps' distortion per grid quad: over both diagonal splits, so that a bilinear quad's
// value does not depend on which corner it starts at (heat_maps.h, metrics.h).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/engine/asset.h"

namespace {

// One grid quad: the unit square on P mapped onto the plane z = 0 at `image` (counter-
// clockwise, seen from +z), its corners listed from `start`; M is one large triangle there.
struct OneQuad {
  cubist::TriangleMesh mesh;
  cubist::GridSurface grid;
  cubist::MapSamples map;
};
OneQuad oneQuad(const std::array<glm::dvec3, 4>& image, int start) {
  const std::array<glm::dvec3, 4> square = {glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 0),
                                            glm::dvec3(0, 1, 0)};
  OneQuad q;
  q.mesh.positions = {{-10, -10, 0}, {10, -10, 0}, {0, 10, 0}};
  q.mesh.triangles = {{0, 1, 2}};
  q.grid.resolution = 1;
  for (int k = 0; k < 4; ++k) {
    const int c = (start + k) % 4;
    q.grid.domain.positions.push_back(square[std::size_t(c)]);
    q.map.position.push_back(image[std::size_t(c)]);
    q.map.meshTriangle.push_back(0);
  }
  q.grid.domain.quads = {{0, 1, 2, 3}};
  q.grid.quadBaseFace = {0};
  return q;
}

TEST(GridQuadDistortion, IsTheMeanOfBothDiagonalSplits) {
  // A trapezoid: the two splits of the square see different triangles.
  const std::array<glm::dvec3, 4> image = {glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0), glm::dvec3(1.3, 1, 0),
                                           glm::dvec3(0.4, 1.2, 0)};
  const OneQuad a = oneQuad(image, 0), b = oneQuad(image, 1);
  const cubist::MapMetrics splitA = cubist::distortionMetrics(a.mesh, a.grid, a.map);
  const cubist::MapMetrics splitB = cubist::distortionMetrics(b.mesh, b.grid, b.map);
  ASSERT_GT(std::fabs(splitA.angleDistortion - splitB.angleDistortion), 1e-3) << "the splits differ";
  const auto da = cubist::gridQuadDistortion(a.mesh, a.grid, a.map, cubist::kHeatFoldedAngle);
  const auto db = cubist::gridQuadDistortion(b.mesh, b.grid, b.map, cubist::kHeatFoldedAngle);
  ASSERT_EQ(da.size(), 1u);
  // The paper's single-split metric averages one split's two (equal-area) triangles.
  EXPECT_NEAR(da[0].angle, 0.5 * (splitA.angleDistortion + splitB.angleDistortion), 1e-5);
  EXPECT_NEAR(da[0].angle, db[0].angle, 1e-5) << "starting at another corner changes nothing";
  EXPECT_NEAR(da[0].logArea, db[0].logArea, 1e-5);
  EXPECT_EQ(da[0].folded, 0);
}

TEST(GridQuadDistortion, AnIsometryIsOneAndAFoldCounts) {
  const std::array<glm::dvec3, 4> square = {glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 0),
                                            glm::dvec3(0, 1, 0)};
  const OneQuad same = oneQuad(square, 0);
  const auto d = cubist::gridQuadDistortion(same.mesh, same.grid, same.map, cubist::kHeatFoldedAngle);
  EXPECT_NEAR(d[0].angle, 1.0, 1e-6);
  EXPECT_NEAR(d[0].logArea, 0.0, 1e-6);
  // A corner pulled across the opposite diagonal folds the two triangles that contain it.
  const std::array<glm::dvec3, 4> folded = {glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0), glm::dvec3(0.2, 0.2, 0),
                                            glm::dvec3(0, 1, 0)};
  const OneQuad f = oneQuad(folded, 0);
  const auto df = cubist::gridQuadDistortion(f.mesh, f.grid, f.map, cubist::kHeatFoldedAngle);
  EXPECT_EQ(df[0].folded, 1);
  EXPECT_GT(df[0].angle, 0.25f * cubist::kHeatFoldedAngle);
}

}  // namespace
