// The ACC patch pipelines on the sample asset that the CubistSampleAsset fixture bakes
// (bunny-small: 200 base faces, most of them Gregory, vertices of valence 3 to 6, vector
// displacement), in-process on lavapipe with validation on: GPU equals CPU (engine's
// displacedPosition, and evaluate() with displacement off), and no cracks with the
// displacement on, as in patch_test.cpp.
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "patch_checks.h"
#include "runtime_test_support.h"
#include "uniform_surface.h"

namespace cubist::test {
namespace {

const std::filesystem::path kSample = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/sample.cubist";

class SamplePatches : public ::testing::Test {
protected:
  static void SetUpTestSuite() { useTemporaryRuntimeDir(); }
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kSample)) << kSample << " is missing: the CubistSampleAsset fixture makes it";
    asset_ = readAsset(kSample);
    mesh_ = runtime::buildPatchMesh(asset_);
  }
  static runtime::RenderOptions options(std::optional<float> level, runtime::TessSpacing spacing) {
    runtime::RenderOptions o;
    o.width = o.height = 400;
    o.tess.uniformLevel = level;
    o.tess.spacing = spacing;
    o.tess.cull = false;  // the checks want both faces of every edge
    return o;
  }
  Asset asset_;
  runtime::PatchMesh mesh_;
};

TEST_F(SamplePatches, HasExtraordinaryVerticesOfValenceThreeFiveAndSix) {
  ASSERT_GE(mesh_.valenceHistogram.size(), 7u);
  EXPECT_GT(mesh_.valenceHistogram[3], 0u);
  EXPECT_GT(mesh_.valenceHistogram[5], 0u);
  EXPECT_GT(mesh_.valenceHistogram[6], 0u);
  EXPECT_GT(mesh_.gregory.count, 0u);
}

TEST_F(SamplePatches, HasVectorDisplacement) {
  ASSERT_TRUE(asset_.displacement.has_value());
  EXPECT_EQ(asset_.displacement->mode, DisplacementMode::Vector);
  EXPECT_EQ(asset_.displacement->tiles.size(), asset_.base.quads.size());
}

TEST_F(SamplePatches, GpuEvaluationEqualsCpu) {
  ASSERT_TRUE(asset_.displacement.has_value());
  using runtime::TessSpacing;
  const std::pair<std::optional<float>, TessSpacing> cases[] = {
      {5.0f, TessSpacing::Equal}, {33.0f, TessSpacing::Equal}, {std::nullopt, TessSpacing::FractionalOdd}};
  for (bool displaced : {true, false}) {
    for (const auto& [level, spacing] : cases) {
      runtime::RenderOptions o = options(level, spacing);
      o.displacement = displaced;
      // Screen-space levels on a view large enough that patches of different screen sizes
      // need different tile levels: on 400 pixels the relaxed sample's even grid needs one.
      if (!level) o.width = o.height = 1024;
      SCOPED_TRACE(describe(o.tess) + (displaced ? ", displaced" : ", bare ACC"));
      runtime::TessCapture capture = captureOnGpu(asset_, mesh_, o);
      GpuCpuReport report = compareWithCpu(asset_, mesh_, capture, 1e-5, displaced);
      EXPECT_GT(report.edgeVertices, 0u);
      std::set<uint32_t> levels;
      for (const gpu::CapturedVertex& v : capture.vertices) levels.insert(v.level);
      if (displaced && !level) {
        EXPECT_GE(levels.size(), 2u) << "screen-space levels should pick several tile levels";
      }
      std::cout << describe(o.tess) << (displaced ? ", displaced: " : ", bare ACC: ") << report.vertices
                << " vertices, " << levels.size() << " tile level(s), max |GPU - CPU| = " << report.maxRelativeError
                << " of the diagonal\n";
    }
  }
}

TEST_F(SamplePatches, SharedEdgesAreBitIdentical) {
  using runtime::TessSpacing;
  const std::pair<std::optional<float>, TessSpacing> cases[] = {
      {4.0f, TessSpacing::Equal},         {11.0f, TessSpacing::Equal},        {5.0f, TessSpacing::FractionalOdd},
      {9.4f, TessSpacing::FractionalOdd}, {std::nullopt, TessSpacing::Equal}, {std::nullopt, TessSpacing::FractionalOdd}};
  for (const auto& [level, spacing] : cases) {
    runtime::RenderOptions o = options(level, spacing);
    SCOPED_TRACE(describe(o.tess));
    WatertightReport report = checkWatertight(asset_, captureOnGpu(asset_, mesh_, o),
                                              level ? runtime::effectiveSegments(*level, spacing) : 0u);
    EXPECT_EQ(report.cornerVertices, asset_.base.positions.size());
    EXPECT_GE(report.edgeVertexPairs, report.sharedEdges);
    std::cout << describe(o.tess) << ": " << report.sharedEdges << " shared edges, " << report.edgeVertexPairs
              << " vertex pairs and " << report.cornerVertices << " corners compared, " << report.mismatches
              << " differ\n";
  }
}

// Screen-space levels from cameras all around, near and far (some patches small on screen,
// some large, some partly out of view): every shared edge still bit-identical.
TEST_F(SamplePatches, SharedEdgesAreBitIdenticalUnderAdaptiveLevelsFromManyCameras) {
  for (float distance : {0.0f, 0.5f})
    for (float azimuth : {0.0f, 100.0f, 220.0f})
      for (float elevation : {-45.0f, 30.0f}) {
        runtime::RenderOptions o = options(std::nullopt, runtime::TessSpacing::FractionalOdd);
        o.tess.pixelsPerSegment = 5.0f;
        o.azimuthDegrees = azimuth;
        o.elevationDegrees = elevation;
        if (distance > 0.0f) o.distance = distance * mesh_.radius * 3.0f;
        SCOPED_TRACE("azimuth " + std::to_string(azimuth) + ", elevation " + std::to_string(elevation) +
                     (distance > 0.0f ? ", close" : ", framed"));
        WatertightReport report = checkWatertight(asset_, captureOnGpu(asset_, mesh_, o), 0u);
        EXPECT_EQ(report.mismatches, 0u);
        EXPECT_GT(report.sharedEdges, 0u);
      }
}

// The control stage culls exactly the patches the CPU's copy of its test culls (the CPU plans
// the draws and counts the statistics with it).
TEST_F(SamplePatches, CullingOnTheGpuMatchesTheCpu) {
  std::size_t culledSomewhere = 0;
  for (float azimuth : {0.0f, 90.0f, 180.0f, 270.0f})
    for (float distance : {0.0f, 0.5f}) {
      runtime::RenderOptions o = options(std::nullopt, runtime::TessSpacing::FractionalOdd);
      o.tess.cull = true;
      o.azimuthDegrees = azimuth;
      if (distance > 0.0f) o.distance = distance * mesh_.radius * 3.0f;
      const runtime::TessCapture capture = captureOnGpu(asset_, mesh_, o);
      std::set<uint32_t> drawn;
      for (const gpu::CapturedVertex& v : capture.vertices) drawn.insert(v.face);
      EXPECT_EQ(capture.stats.patches - capture.stats.patchesCulled, drawn.size()) << "azimuth " << azimuth;
      culledSomewhere += capture.stats.patchesCulled;
    }
  EXPECT_GT(culledSomewhere, 0u);
}

// The uniform far field (uniform_surface.h) is the surface the tessellator draws at its level:
// every vertex where the equal-spacing pipeline puts one at that level, closed (every edge in
// two triangles), and the level chosen is the least that covers the patches' requests.
TEST_F(SamplePatches, UniformSurfaceIsTheTessellatedSurfaceAtItsLevel) {
  EXPECT_EQ(runtime::farFieldLevel(0.5f), 1u);
  EXPECT_EQ(runtime::farFieldLevel(1.0f), 1u);
  EXPECT_EQ(runtime::farFieldLevel(1.01f), 2u);
  EXPECT_EQ(runtime::farFieldLevel(4.0f), 4u);
  EXPECT_EQ(runtime::farFieldLevel(4.5f), 0u);
  const float diagonal = mesh_.diagonal;
  for (uint32_t level : runtime::kUniformFarFieldLevels) {
    SCOPED_TRACE("level " + std::to_string(level));
    const runtime::UniformSurface surface = runtime::tessellateUniform(asset_, mesh_, level, true);
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (std::size_t t = 0; t < surface.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = surface.indices[t + k], b = surface.indices[t + (k + 1) % 3];
        ++edges[{std::min(a, b), std::max(a, b)}];
      }
    std::size_t open = 0;
    for (const auto& [edge, count] : edges) open += count != 2 ? 1u : 0u;
    EXPECT_EQ(open, 0u) << "edges not shared by exactly two triangles";
    EXPECT_EQ(surface.indices.size(), 6u * level * level * asset_.base.quads.size());

    runtime::RenderOptions o = options(float(level), runtime::TessSpacing::Equal);
    const runtime::TessCapture capture = captureOnGpu(asset_, mesh_, o);
    std::set<std::tuple<float, float, float>> gpu;
    for (const gpu::CapturedVertex& v : capture.vertices) gpu.insert({v.x, v.y, v.z});
    // Every uniform vertex lies where the GPU put one (to float rounding: an edge vertex was
    // evaluated by one of its faces, the GPU's by both at the canonical parameter).
    std::vector<glm::vec3> gpuPoints;
    for (const auto& [x, y, z] : gpu) gpuPoints.emplace_back(x, y, z);
    double worst = 0.0;
    for (const runtime::SurfaceVertex& v : surface.vertices) {
      double nearest = INFINITY;
      for (const glm::vec3& p : gpuPoints) nearest = std::min(nearest, double(glm::length(p - v.position)));
      worst = std::max(worst, nearest / double(diagonal));
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_EQ(surface.vertices.size(), gpu.size()) << "one welded vertex per distinct GPU point";
  }
}

// The shading normal of the displaced surface carries the displacement's detail: its image
// differs from the bare ACC surface's far more than from its own copy one displacement step
// away, and the CPU computes the same normal (displacedNormal) as the GPU draws.
TEST_F(SamplePatches, DisplacedNormalsShadeTheDetail) {
  runtime::ValidationLog log;
  runtime::GpuOptions gpu;
  gpu.validation = true;
  gpu.log = &log;
  runtime::RenderOptions o = options(8.0f, runtime::TessSpacing::FractionalOdd);
  o.width = o.height = 200;
  const runtime::RgbaImage displaced = runtime::renderOffscreen(asset_, o, gpu);
  o.displacementScale = 0.98f;
  const runtime::RgbaImage nearly = runtime::renderOffscreen(asset_, o, gpu);
  o.displacement = false;
  const runtime::RgbaImage bare = runtime::renderOffscreen(asset_, o, gpu);
  for (const std::string& m : log.messages) ADD_FAILURE() << m;
  auto meanDifference = [](const runtime::RgbaImage& a, const runtime::RgbaImage& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
    return sum / static_cast<double>(a.pixels.size());
  };
  const double nearlyVsDisplaced = meanDifference(displaced, nearly), bareVsDisplaced = meanDifference(displaced, bare);
  EXPECT_GT(bareVsDisplaced, 0.5);
  EXPECT_LT(nearlyVsDisplaced, 0.25 * bareVsDisplaced) << nearlyVsDisplaced << " vs " << bareVsDisplaced;
  // Unit, and facing the ACC normal's side, wherever the CPU evaluates it.
  for (uint32_t f = 0; f < asset_.base.quads.size(); f += 9)
    for (const float u : {0.0f, 0.3f, 1.0f}) {
      const glm::vec3 n = displacedNormal(asset_, mesh_.acc, f, u, 0.6f, 8.0f);
      EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
      EXPECT_GT(glm::dot(n, evaluate(mesh_.acc, f, u, 0.6f).normal), 0.0f);
    }
}

// The morph sample (CubistSampleAsset fixture, bake_morph_asset): bunny-small with the
// stretched bunny-wide as its target, blended 50/50.
const std::filesystem::path kMorph = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/morph.cubist";

class MorphPatches : public SamplePatches {
protected:
  void SetUp() override { load(kMorph); }
  void load(const std::filesystem::path& path) {
    ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: the CubistSampleAsset fixture makes it";
    asset_ = readAsset(path);
    mesh_ = runtime::buildPatchMesh(asset_);
    ASSERT_EQ(asset_.morphTargets.size(), 1u);
    ASSERT_EQ(asset_.morphTargets[0].name, "bunny-wide");
  }
  // Every tessellated shared-edge vertex bit-identical from both patches with bunny-wide
  // blended at `weight`, at three tessellations.
  void expectSharedEdgesBitIdentical(float weight) {
    using runtime::TessSpacing;
    const std::pair<std::optional<float>, TessSpacing> cases[] = {
        {5.0f, TessSpacing::FractionalOdd}, {std::nullopt, TessSpacing::FractionalOdd}, {11.0f, TessSpacing::Equal}};
    for (const auto& [level, spacing] : cases) {
      runtime::RenderOptions o = options(level, spacing);
      o.morph = {{"bunny-wide", weight}};
      SCOPED_TRACE(describe(o.tess));
      WatertightReport report = checkWatertight(asset_, captureOnGpu(asset_, mesh_, o),
                                                level ? runtime::effectiveSegments(*level, spacing) : 0u);
      EXPECT_EQ(report.cornerVertices, asset_.base.positions.size());
      EXPECT_EQ(report.mismatches, 0u);
    }
  }
  // The tessellations the GPU-vs-CPU cases run, each captured with bunny-wide at blend's
  // weight and compared with the CPU (within 1e-5 of the diagonal); `check` gets each capture.
  template <typename Check>
  void compareBlendWithCpu(const MorphBlend& blend, Check check) {
    using runtime::TessSpacing;
    const std::pair<std::optional<float>, TessSpacing> cases[] = {{7.0f, TessSpacing::Equal},
                                                                  {std::nullopt, TessSpacing::FractionalOdd}};
    for (const auto& [level, spacing] : cases) {
      runtime::RenderOptions o = options(level, spacing);
      o.morph = {{"bunny-wide", blend.weights.x}};
      SCOPED_TRACE(describe(o.tess));
      const runtime::TessCapture capture = captureOnGpu(asset_, mesh_, o);
      const GpuCpuReport report = compareWithCpu(asset_, mesh_, capture, 1e-5, true, &blend);
      EXPECT_GT(report.edgeVertices, 0u);
      check(o, capture, report);
    }
  }
  static MorphBlend half() {
    MorphBlend blend;
    blend.count = 1;
    blend.weights = glm::vec4(0.5f, 0.0f, 0.0f, 0.0f);
    return blend;
  }
};

TEST_F(MorphPatches, GpuEvaluationEqualsCpuAtHalfWeight) {
  const MorphBlend blend = half();
  compareBlendWithCpu(blend, [&](const runtime::RenderOptions& o, const runtime::TessCapture& capture,
                                 const GpuCpuReport& report) {
    // The blend really moves the surface: half of the stretch (about 0.01 at the ends).
    double moved = 0.0;
    for (const gpu::CapturedVertex& v : capture.vertices) {
      const glm::vec3 plain = displacedPosition(asset_, mesh_.acc, v.face, v.u, v.v, test::captureDensity(asset_, v));
      const glm::vec3 morphed = displacedPosition(asset_, mesh_.acc, v.face, v.u, v.v, test::captureDensity(asset_, v), blend);
      moved = std::max(moved, double(glm::length(morphed - plain)) / double(mesh_.diagonal));
    }
    EXPECT_GT(moved, 0.02);
    std::cout << describe(o.tess) << ", morph bunny-wide=0.5: " << report.vertices
              << " vertices, max |GPU - CPU| = " << report.maxRelativeError
              << " of the diagonal; the blend moves vertices by up to " << moved << " of it\n";
  });
}

TEST_F(MorphPatches, SharedEdgesAreBitIdenticalWhenBlended) { expectSharedEdgesBitIdentical(0.5f); }

// The painted morph sample (bake_morph_asset): the same target with per-texel weights painted
// over bunny-wide, rising linearly from 0 at its left end to 1 at its right end.
const std::filesystem::path kPaintedMorph = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/morph-painted.cubist";

class PaintedMorphPatches : public MorphPatches {
protected:
  void SetUp() override {
    load(kPaintedMorph);
    ASSERT_TRUE(asset_.morphTargets[0].weights.has_value());
  }
};

TEST_F(PaintedMorphPatches, GpuEvaluationEqualsCpuWithPerTexelWeights) {
  MorphBlend blend;
  blend.count = 1;
  blend.weights = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  Asset unpainted = asset_;
  unpainted.morphTargets[0].weights.reset();
  compareBlendWithCpu(blend, [&](const runtime::RenderOptions& o, const runtime::TessCapture& capture,
                                 const GpuCpuReport& report) {
    // The painted weights hold the left end back: there the full blend moves the surface by
    // far less than the unpainted target's full blend.
    double leftPainted = 0.0, leftFull = 0.0, rightPainted = 0.0;
    for (const gpu::CapturedVertex& v : capture.vertices) {
      const glm::vec3 rest = displacedPosition(asset_, mesh_.acc, v.face, v.u, v.v, test::captureDensity(asset_, v));
      const glm::vec3 full = displacedPosition(unpainted, mesh_.acc, v.face, v.u, v.v, test::captureDensity(asset_, v), blend);
      const glm::vec3 painted = displacedPosition(asset_, mesh_.acc, v.face, v.u, v.v, test::captureDensity(asset_, v), blend);
      const double movedFull = glm::length(full - rest), movedPainted = glm::length(painted - rest);
      if (full.x < -0.09f) {
        leftFull = std::max(leftFull, movedFull);
        leftPainted = std::max(leftPainted, movedPainted);
      }
      if (full.x > 0.06f) rightPainted = std::max(rightPainted, movedPainted);
    }
    EXPECT_GT(leftFull, 0.015);
    EXPECT_LT(leftPainted, 0.3 * leftFull);
    EXPECT_GT(rightPainted, 0.015);
    std::cout << describe(o.tess) << ", painted bunny-wide=1: " << report.vertices
              << " vertices, max |GPU - CPU| = " << report.maxRelativeError << " of the diagonal; left end moved "
              << leftPainted << " (unpainted " << leftFull << "), right end " << rightPainted << "\n";
  });
}

TEST_F(PaintedMorphPatches, SharedEdgesAreBitIdenticalWithPerTexelWeights) { expectSharedEdgesBitIdentical(0.8f); }

}  // namespace
}  // namespace cubist::test
