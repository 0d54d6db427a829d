// Reverse subdivision: the fit recovers known control nets from their own limit surface
// (evaluated here through OpenSubdiv's patch table, not through the fit's limit stencils),
// approximates a sphere, stays solvable with few samples, and is fast at bake sizes.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>

#include <glm/geometric.hpp>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "cubist/baker/base/base_fit.h"

namespace cubist {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
using Cell = std::array<int, 3>;

std::string sci(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
}

// The surface of a union of unit cells, each cell face split into split x split quads,
// welded on the lattice, counter-clockwise seen from outside.
QuadMesh cellSurface(const std::vector<Cell>& cells, int split) {
  const auto filled = [&](Cell c) { return std::find(cells.begin(), cells.end(), c) != cells.end(); };
  QuadMesh mesh;
  std::map<Cell, uint32_t> index;
  const auto vertex = [&](Cell p) {
    auto [it, inserted] = index.emplace(p, static_cast<uint32_t>(mesh.positions.size()));
    if (inserted) mesh.positions.emplace_back(glm::dvec3(p[0], p[1], p[2]) / double(split));
    return it->second;
  };
  for (const Cell& cell : cells)
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        Cell neighbour = cell;
        neighbour[axis] += side ? 1 : -1;
        if (filled(neighbour)) continue;
        // Tangents a, b with a x b the outward normal.
        int a = (axis + 1) % 3, b = (axis + 2) % 3;
        if (!side) std::swap(a, b);
        Cell origin{cell[0] * split, cell[1] * split, cell[2] * split};
        origin[axis] += side * split;
        for (int i = 0; i < split; ++i)
          for (int j = 0; j < split; ++j) {
            const auto at = [&](int di, int dj) {
              Cell p = origin;
              p[a] += i + di;
              p[b] += j + dj;
              return vertex(p);
            };
            mesh.quads.push_back({at(0, 0), at(1, 0), at(1, 1), at(0, 1)});
          }
      }
  return mesh;
}

std::vector<int> valences(const QuadMesh& mesh) {
  std::vector<int> valence(mesh.positions.size(), 0);
  for (const auto& quad : mesh.quads)
    for (uint32_t v : quad) ++valence[v];  // closed quad mesh: faces around v = edges at v
  return valence;
}

// The limit surface through OpenSubdiv's other evaluation path: refine the primvar level by
// level, compute the Gregory end-cap points, then evaluate patch bases found by a PatchMap.
class PatchEvaluator {
public:
  PatchEvaluator(const QuadMesh& mesh, int isolationLevel) {
    std::vector<int> vertsPerFace(mesh.quads.size(), 4), indices;
    for (const auto& quad : mesh.quads)
      for (uint32_t v : quad) indices.push_back(int(v));
    Far::TopologyDescriptor descriptor;
    descriptor.numVertices = int(mesh.positions.size());
    descriptor.numFaces = int(mesh.quads.size());
    descriptor.numVertsPerFace = vertsPerFace.data();
    descriptor.vertIndicesPerFace = indices.data();
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    refiner_.reset(Factory::Create(descriptor, Factory::Options(Sdc::SCHEME_CATMARK, Sdc::Options())));
    Far::PatchTableFactory::Options options{static_cast<unsigned>(isolationLevel)};
    options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    options.SetPatchPrecision<double>();
    refiner_->RefineAdaptive(options.GetRefineAdaptiveOptions());
    patches_.reset(Far::PatchTableFactory::Create(*refiner_, options));
    map_ = std::make_unique<Far::PatchMap>(*patches_);
  }

  std::vector<glm::dvec3> evaluate(const std::vector<glm::dvec3>& control, const std::vector<uint32_t>& face,
                                   const std::vector<glm::dvec2>& uv) const {
    const int refined = refiner_->GetNumVerticesTotal();
    std::vector<Point> points(std::size_t(refined + patches_->GetNumLocalPoints()));
    for (std::size_t v = 0; v < control.size(); ++v) points[v].p = control[v];
    Far::PrimvarRefinerReal<double> primvar(*refiner_);
    Point* source = points.data();
    for (int level = 1; level <= refiner_->GetMaxLevel(); ++level) {
      Point* destination = source + refiner_->GetLevel(level - 1).GetNumVertices();
      primvar.Interpolate(level, source, destination);
      source = destination;
    }
    if (const auto* local = patches_->GetLocalPointStencilTable<double>())
      local->UpdateValues(points.data(), points.data() + refined);

    std::vector<glm::dvec3> result;
    for (std::size_t i = 0; i < face.size(); ++i) {
      const auto* handle = map_->FindPatch(int(face[i]), uv[i].x, uv[i].y);
      EXPECT_NE(handle, nullptr);
      double weights[20];
      patches_->EvaluateBasis(*handle, uv[i].x, uv[i].y, weights);
      const auto cvs = patches_->GetPatchVertices(*handle);
      glm::dvec3 p(0.0);
      for (int k = 0; k < cvs.size(); ++k) p += weights[k] * points[std::size_t(cvs[k])].p;
      result.push_back(p);
    }
    return result;
  }

private:
  struct Point {
    glm::dvec3 p{0.0};
    void Clear() { p = glm::dvec3(0.0); }
    void AddWithWeight(const Point& source, double weight) { p += weight * source.p; }
  };
  std::unique_ptr<Far::TopologyRefiner> refiner_;
  std::unique_ptr<Far::PatchTable> patches_;
  std::unique_ptr<Far::PatchMap> map_;
};

// A (res + 1)^2 grid of (u, v) on every face, corners and edges included (as S_n's vertices).
void gridSamples(std::size_t faces, int res, std::vector<uint32_t>& face, std::vector<glm::dvec2>& uv) {
  for (std::size_t f = 0; f < faces; ++f)
    for (int j = 0; j <= res; ++j)
      for (int i = 0; i <= res; ++i) {
        face.push_back(uint32_t(f));
        uv.emplace_back(double(i) / res, double(j) / res);
      }
}

glm::dvec3 bilinear(const QuadMesh& mesh, uint32_t face, glm::dvec2 uv) {
  const auto& q = mesh.quads[face];
  const auto& p = mesh.positions;
  return (1 - uv.x) * (1 - uv.y) * p[q[0]] + uv.x * (1 - uv.y) * p[q[1]] + uv.x * uv.y * p[q[2]] +
         (1 - uv.x) * uv.y * p[q[3]];
}

void expectRecovers(const QuadMesh& original, double smoothness) {
  std::vector<uint32_t> face;
  std::vector<glm::dvec2> uv;
  gridSamples(original.quads.size(), 8, face, uv);
  const BaseFitOptions options{.smoothness = smoothness};
  const auto targets = PatchEvaluator(original, options.isolationLevel).evaluate(original.positions, face, uv);

  QuadMesh perturbed = original;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  for (auto& p : perturbed.positions) p += glm::dvec3(noise(random), noise(random), noise(random));

  const BaseFitResult fit = fitBaseMesh(perturbed, face, uv, targets, options);
  EXPECT_EQ(fit.samples, face.size());
  EXPECT_EQ(fit.base.quads, original.quads);
  double worst = 0.0;
  for (std::size_t v = 0; v < original.positions.size(); ++v)
    worst = std::max(worst, glm::length(fit.base.positions[v] - original.positions[v]));
  testing::Test::RecordProperty("controlError", sci(worst));
  testing::Test::RecordProperty("maxResidual", sci(fit.maxResidual));
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(fit.maxResidual, 1e-9);
  EXPECT_LE(fit.rmsResidual, fit.maxResidual);
}

// The bare cube is the one closed quad mesh whose vertices all have valence 3, and there
// the checkerboard (+1, -1 on alternate vertices) is invisible in the limit: every face,
// edge and (valence-3) vertex rule maps it to 0. So the samples alone cannot fix the control
// points; a whisper of the regulariser picks the fairest net, which is the cube itself (its
// Laplacian is orthogonal to the checkerboard).
TEST(BaseFit, RecoversCubeControlNet) {
  const QuadMesh cube = cellSurface({{0, 0, 0}}, 1);
  ASSERT_EQ(cube.quads.size(), 6u);
  expectRecovers(cube, 1e-9);
}

TEST(BaseFit, CubeWithoutRegulariserIsSingular) {
  const QuadMesh cube = cellSurface({{0, 0, 0}}, 1);
  std::vector<uint32_t> face;
  std::vector<glm::dvec2> uv;
  gridSamples(cube.quads.size(), 8, face, uv);
  const auto targets = PatchEvaluator(cube, 4).evaluate(cube.positions, face, uv);
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the fit runs OpenMP, which a fork would hang
  EXPECT_DEATH((void)fitBaseMesh(cube, face, uv, targets, {.smoothness = 0.0}),
               "normal equations are singular");
}

TEST(BaseFit, RecoversLShapedPolycubeWithValence3And5) {
  const QuadMesh shape = cellSurface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 1);
  const auto valence = valences(shape);
  EXPECT_NE(std::count(valence.begin(), valence.end(), 3), 0);
  EXPECT_NE(std::count(valence.begin(), valence.end(), 5), 0);
  expectRecovers(shape, 0.0);
}

TEST(BaseFit, RecoversSplitPolycubeWithRegularFaces) {
  // Split once, most faces are regular bicubic patches and the irregular ones are refined.
  expectRecovers(cellSurface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 2), 0.0);
}

// A 3x3-split cube's middle quads are regular and flat with a uniform grid of 16 control
// points, where the bicubic B-spline reproduces the bilinear map: so the limit at (u, v)
// there is the quad's own bilinear point, which pins the corner convention (0,0),(1,0),
// (1,1),(0,1) that the fit and the recovery tests rely on.
TEST(BaseFit, UvConventionMatchesQuadCorners) {
  const QuadMesh cube = cellSurface({{0, 0, 0}}, 3);
  std::vector<uint32_t> face;
  std::vector<glm::dvec2> uv;
  for (uint32_t f = 4; f < cube.quads.size(); f += 9)  // quad 4 of each 3x3 block is the middle
    for (glm::dvec2 at : {glm::dvec2(0.1, 0.2), glm::dvec2(0.9, 0.3), glm::dvec2(0.7, 0.8)}) {
      face.push_back(f);
      uv.push_back(at);
    }
  const auto limit = PatchEvaluator(cube, 4).evaluate(cube.positions, face, uv);
  for (std::size_t i = 0; i < face.size(); ++i)
    EXPECT_LT(glm::length(limit[i] - bilinear(cube, face[i], uv[i])), 1e-12) << "sample " << i;
}

// Unit sphere points at the samples of a centred cube's 4x4-split faces.
struct SphereCase {
  QuadMesh topology;
  std::vector<uint32_t> face;
  std::vector<glm::dvec2> uv;
  std::vector<glm::dvec3> targets;
};
SphereCase sphereCase(int split, int res) {
  SphereCase c;
  c.topology = cellSurface({{0, 0, 0}}, split);
  for (auto& p : c.topology.positions) p = 2.0 * p - glm::dvec3(1.0);
  gridSamples(c.topology.quads.size(), res, c.face, c.uv);
  for (std::size_t i = 0; i < c.face.size(); ++i)
    c.targets.push_back(glm::normalize(bilinear(c.topology, c.face[i], c.uv[i])));
  return c;
}

TEST(BaseFit, ApproximatesSphere) {
  const SphereCase c = sphereCase(4, 8);
  const BaseFitResult fit = fitBaseMesh(c.topology, c.face, c.uv, c.targets);
  EXPECT_EQ(fit.samples, c.face.size());
  EXPECT_TRUE(std::isfinite(fit.rmsResidual) && std::isfinite(fit.maxResidual));
  for (const auto& p : fit.base.positions) EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
  // Measured rms 1.59e-3, max 5.26e-3 of the bbox diagonal (2 sqrt 3), the same with
  // smoothness 0: the residual is parametric, and the cube-to-sphere projection's (u, v)
  // spacing near the corners is not one the limit surface around valence-3 vertices has.
  EXPECT_LT(fit.rmsResidual, 2e-3);
  EXPECT_LT(fit.maxResidual, 7e-3);
  RecordProperty("rmsResidual", sci(fit.rmsResidual));
  RecordProperty("maxResidual", sci(fit.maxResidual));
}

TEST(BaseFit, RegulariserMakesFewSamplesSolvable) {
  // The centre of every fourth face of a 4x4-split cube: 24 samples for 98 control points.
  const SphereCase all = sphereCase(4, 2);
  SphereCase few;
  few.topology = all.topology;
  for (std::size_t i = 0; i < all.face.size(); ++i)
    if (all.face[i] % 4 == 0 && all.uv[i] == glm::dvec2(0.5, 0.5)) {
      few.face.push_back(all.face[i]);
      few.uv.push_back(all.uv[i]);
      few.targets.push_back(all.targets[i]);
    }
  ASSERT_EQ(few.face.size(), 24u);
  ASSERT_LT(few.face.size(), few.topology.positions.size());

  const BaseFitResult fit = fitBaseMesh(few.topology, few.face, few.uv, few.targets);
  for (const auto& p : fit.base.positions) {
    ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
    EXPECT_LT(glm::length(p), 3.0);  // fair, not blown up by a near-singular solve
  }
  testing::Test::RecordProperty("maxResidual", sci(fit.maxResidual));
  EXPECT_LT(fit.maxResidual, 1e-4);  // 24 samples, 98 points: nearly interpolated

  // Without the regulariser the same system is rank-deficient, which the fit refuses.
  const BaseFitOptions unregularised{.smoothness = 0.0};
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH((void)fitBaseMesh(few.topology, few.face, few.uv, few.targets, unregularised),
               "normal equations are singular");
}

// Speed is measured by tools/bench (per-stage times in report.json), never asserted here:
// a timed test flakes on a shared 2-core machine.
TEST(BaseFit, BakeSizedFitIsAccurate) {
  // About the bunny's size: 216 base faces, 33 x 33 samples each (level 5), ~235k samples.
  const SphereCase c = sphereCase(6, 32);
  const auto start = std::chrono::steady_clock::now();
  const BaseFitResult fit = fitBaseMesh(c.topology, c.face, c.uv, c.targets);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("seconds", sci(seconds));
  RecordProperty("samples", std::to_string(fit.samples));
  std::printf("base fit: %zu samples, %zu faces, %.3f s, rms %.2e, max %.2e\n", fit.samples,
              c.topology.quads.size(), seconds, fit.rmsResidual, fit.maxResidual);
  EXPECT_LT(fit.rmsResidual, 1e-3);
  EXPECT_EQ(fit.samples, c.face.size());
}

}  // namespace
}  // namespace cubist
