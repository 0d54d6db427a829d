// The ACC patch pipelines on assets the test builds itself (a tripod polycube with valence
// 3, 5 and 6 vertices, and the L shape), in-process on lavapipe with validation on:
//  - the patch layout and the draw batching on the CPU;
//  - GPU equals CPU: every vertex the evaluation stage evaluates (captured into a storage
//    buffer with its face, (u, v) and canonical edge parameter) matches engine's evaluate()
//    within 1e-5 of the bounding-box diagonal, at uniform levels up to 64 (where an unbatched
//    draw would exceed lavapipe's 65536-vertex chunk limit) and at screen-space levels;
//  - no cracks: on every shared edge both faces put bitwise-identical vertices, in both
//    spacings and at several levels, uniform and screen-space (different per edge).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "camera.h"
#include "draw_mesh.h"
#include "patch_checks.h"
#include "scene_renderer.h"
#include "runtime_test_support.h"

namespace cubist::test {
namespace {

constexpr double kGpuCpuTolerance = 1e-5;

class PatchPipelines : public ::testing::Test {
protected:
  static void SetUpTestSuite() { useTemporaryRuntimeDir(); }
  static runtime::RenderOptions options(std::optional<float> level, runtime::TessSpacing spacing) {
    runtime::RenderOptions o;
    o.width = o.height = 256;
    o.tess.uniformLevel = level;
    o.tess.spacing = spacing;
    o.tess.cull = false;  // the checks want both faces of every edge
    o.tess.pixelsPerSegment = 6.0f;
    return o;
  }
};

TEST_F(PatchPipelines, TripodHasTheIrregularValencesUnderTest) {
  runtime::PatchMesh mesh = runtime::buildPatchMesh(tripodAsset());
  ASSERT_GE(mesh.valenceHistogram.size(), 7u);
  EXPECT_GT(mesh.valenceHistogram[3], 0u);
  EXPECT_GT(mesh.valenceHistogram[4], 0u);
  EXPECT_GT(mesh.valenceHistogram[5], 0u);
  EXPECT_GT(mesh.valenceHistogram[6], 0u);
  EXPECT_GT(mesh.regular.count, 0u);
  EXPECT_GT(mesh.gregory.count, 0u);
}

TEST_F(PatchPipelines, ListsHoldEveryFaceOnceWithItsControlPoints) {
  const Asset asset = tripodAsset();
  runtime::PatchMesh mesh = runtime::buildPatchMesh(asset);
  EXPECT_EQ(mesh.regular.count + mesh.gregory.count, asset.base.quads.size());
  EXPECT_EQ(mesh.records.size(), asset.base.quads.size());
  EXPECT_EQ(mesh.points.size(), mesh.regular.count * 16u + mesh.gregory.count * 20u);
  EXPECT_EQ(mesh.gregory.firstRecord, mesh.regular.count);
  EXPECT_EQ(mesh.gregory.firstPoint, mesh.regular.count * 16u);
  std::set<uint32_t> faces;
  for (uint32_t r = 0; r < mesh.records.size(); ++r) {
    const gpu::PatchRecord& record = mesh.records[r];
    faces.insert(record.face);
    const bool gregory = (record.kindFlags & 16u) != 0;
    EXPECT_EQ(gregory, r >= mesh.gregory.firstRecord);
    EXPECT_EQ(gregory, record.irregular > 0) << "a face is Regular exactly when all its corners have valence 4";
    const AccPatch& patch = mesh.acc.patches[record.face];
    EXPECT_EQ(record.kindFlags & 15u, patch.edgeFlags);
    // The list's points are the face's control points, in order.
    const runtime::PatchList& list = gregory ? mesh.gregory : mesh.regular;
    const uint32_t first = list.firstPoint + (r - list.firstRecord) * list.pointsPerPatch;
    for (uint32_t i = 0; i < patch.pointCount; ++i)
      EXPECT_EQ(mesh.points[first + i].x, mesh.acc.controlPoints[patch.firstFloat + 3 * i]);
  }
  EXPECT_EQ(faces.size(), asset.base.quads.size());
}

TEST(PatchBatching, RangesCoverAllPatchesWithinTheBudget) {
  std::vector<uint32_t> counts = {100, 900, 50, 5000, 10, 10, 4000, 96, 1};
  std::vector<runtime::DrawRange> ranges = runtime::planDraws(counts, 1000);
  uint32_t next = 0;
  for (const runtime::DrawRange& r : ranges) {
    EXPECT_EQ(r.first, next);
    EXPECT_GT(r.count, 0u);
    uint32_t sum = 0;
    for (uint32_t i = r.first; i < r.first + r.count; ++i) sum += counts[i];
    EXPECT_EQ(sum, r.estimatedVertices);
    EXPECT_TRUE(sum <= 1000 || r.count == 1) << "only a single patch may exceed the budget";
    next = r.first + r.count;
  }
  EXPECT_EQ(next, counts.size());
  EXPECT_EQ(ranges.size(), 6u);  // {100,900} {50} {5000} {10,10} {4000} {96,1}
}

TEST(PatchBatching, SegmentsFollowVulkanSpacingRules) {
  using runtime::TessSpacing;
  EXPECT_EQ(runtime::effectiveSegments(0.2f, TessSpacing::Equal), 1u);
  EXPECT_EQ(runtime::effectiveSegments(4.0f, TessSpacing::Equal), 4u);
  EXPECT_EQ(runtime::effectiveSegments(4.1f, TessSpacing::Equal), 5u);
  EXPECT_EQ(runtime::effectiveSegments(64.0f, TessSpacing::Equal), 64u);
  EXPECT_EQ(runtime::effectiveSegments(1.0f, TessSpacing::FractionalOdd), 1u);
  EXPECT_EQ(runtime::effectiveSegments(1.5f, TessSpacing::FractionalOdd), 3u);
  EXPECT_EQ(runtime::effectiveSegments(4.0f, TessSpacing::FractionalOdd), 5u);
  EXPECT_EQ(runtime::effectiveSegments(64.0f, TessSpacing::FractionalOdd), 63u);
  EXPECT_EQ(runtime::estimatedVertices({8, 8, 8, 8}, TessSpacing::Equal), 81u + 32u);
}

// The CPU's per-patch estimate bounds what the evaluation stage really runs, so batches
// sized from it keep their promise (lavapipe's limits are on evaluated vertices).
TEST_F(PatchPipelines, VertexEstimateBoundsTheEvaluatedPoints) {
  const Asset asset = tripodAsset();
  runtime::PatchMesh mesh = runtime::buildPatchMesh(asset);
  for (runtime::TessSpacing spacing : {runtime::TessSpacing::Equal, runtime::TessSpacing::FractionalOdd}) {
    runtime::RenderOptions o = options(std::nullopt, spacing);
    SCOPED_TRACE(describe(o.tess));
    runtime::TessCapture capture = captureOnGpu(asset, mesh, o);
    std::map<uint32_t, std::set<std::pair<float, float>>> points;
    for (const gpu::CapturedVertex& v : capture.vertices) points[v.face].insert({v.u, v.v});
    runtime::DrawMesh framing = runtime::buildDrawMesh(asset);
    vk::FrameView view{{o.width, o.height}, o.azimuthDegrees, o.elevationDegrees,
                       runtime::framingDistance(framing.radius, 1.0f), false, runtime::ColorMode::Shaded, false,
                       o.tess};
    const gpu::PatchConstants constants = vk::patchConstants(framing, view);
    std::set<uint32_t> distinctLevels;
    for (uint32_t r = 0; r < mesh.records.size(); ++r) {
      const std::array<float, 4> levels = runtime::edgeLevels(mesh, r, constants);
      for (float l : levels) distinctLevels.insert(runtime::effectiveSegments(l, spacing));
      const uint32_t face = mesh.records[r].face;
      EXPECT_LE(points[face].size(), runtime::estimatedVertices(levels, spacing)) << "face " << face;
      EXPECT_GT(points[face].size(), runtime::estimatedVertices(levels, spacing) / 2) << "face " << face;
    }
    EXPECT_GE(distinctLevels.size(), 3u) << "screen-space levels should vary between edges";
    EXPECT_GE(capture.stats.drawCalls, 2u);
    EXPECT_LE(capture.stats.maxVerticesPerDraw, runtime::TessOptions{}.vertexBudget);
  }
}

TEST_F(PatchPipelines, GpuEvaluationEqualsCpu) {
  const Asset asset = tripodAsset();
  runtime::PatchMesh mesh = runtime::buildPatchMesh(asset);
  using runtime::TessSpacing;
  const std::pair<std::optional<float>, TessSpacing> cases[] = {
      {3.0f, TessSpacing::Equal},        {16.0f, TessSpacing::Equal},
      {64.0f, TessSpacing::Equal},       {7.3f, TessSpacing::FractionalOdd},
      {std::nullopt, TessSpacing::FractionalOdd}};
  for (const auto& [level, spacing] : cases) {
    runtime::RenderOptions o = options(level, spacing);
    SCOPED_TRACE(describe(o.tess));
    runtime::TessCapture capture = captureOnGpu(asset, mesh, o);
    GpuCpuReport report = compareWithCpu(asset, mesh, capture, kGpuCpuTolerance, false);
    EXPECT_GT(report.edgeVertices, 0u);
    if (level) {
      const uint32_t n = runtime::effectiveSegments(*level, spacing);
      EXPECT_EQ(report.vertices, asset.base.quads.size() * (n + 1) * (n + 1));
    }
    std::cout << describe(o.tess) << ": " << report.vertices << " vertices (" << report.edgeVertices
              << " on edges) in " << capture.stats.drawCalls << " draws, max |GPU - CPU| = "
              << report.maxRelativeError << " of the diagonal\n";
  }
}

TEST_F(PatchPipelines, SharedEdgesAreBitIdentical) {
  for (const Asset& asset : {tripodAsset(), lShapeAsset()}) {
    runtime::PatchMesh mesh = runtime::buildPatchMesh(asset);
    using runtime::TessSpacing;
    const std::pair<std::optional<float>, TessSpacing> cases[] = {
        {2.0f, TessSpacing::Equal},          {5.0f, TessSpacing::Equal},
        {13.0f, TessSpacing::Equal},         {3.0f, TessSpacing::FractionalOdd},
        {6.6f, TessSpacing::FractionalOdd},  {21.25f, TessSpacing::FractionalOdd},
        {std::nullopt, TessSpacing::Equal},  {std::nullopt, TessSpacing::FractionalOdd}};
    for (const auto& [level, spacing] : cases) {
      runtime::RenderOptions o = options(level, spacing);
      SCOPED_TRACE(describe(o.tess));
      runtime::TessCapture capture = captureOnGpu(asset, mesh, o);
      WatertightReport report =
          checkWatertight(asset, capture, level ? runtime::effectiveSegments(*level, spacing) : 0u);
      EXPECT_EQ(report.cornerVertices, asset.base.positions.size());
      EXPECT_GE(report.edgeVertexPairs, report.sharedEdges);
      std::cout << describe(o.tess) << ": " << report.sharedEdges << " shared edges, " << report.edgeVertexPairs
                << " vertex pairs and " << report.cornerVertices << " corners compared, " << report.mismatches
                << " differ\n";
    }
  }
}

// The checker itself: one edge vertex moved by one ulp must be reported as a crack.
TEST_F(PatchPipelines, WatertightCheckSeesAOneUlpCrack) {
  const Asset asset = tripodAsset();
  runtime::PatchMesh mesh = runtime::buildPatchMesh(asset);
  runtime::TessCapture capture = captureOnGpu(asset, mesh, options(4.0f, runtime::TessSpacing::Equal));
  auto victim = std::find_if(capture.vertices.begin(), capture.vertices.end(), [](const gpu::CapturedVertex& v) {
    return v.edge == 1 && v.v > 0.0f && v.v < 1.0f;
  });
  ASSERT_NE(victim, capture.vertices.end());
  const gpu::CapturedVertex moved = *victim;
  for (gpu::CapturedVertex& v : capture.vertices)  // every copy of it, so that repeats still agree
    if (v.face == moved.face && v.u == moved.u && v.v == moved.v) v.y = std::nextafter(v.y, INFINITY);
  ::testing::TestPartResultArray failures;
  WatertightReport report;
  {
    ::testing::ScopedFakeTestPartResultReporter intercept(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
    report = checkWatertight(asset, capture, 4);
  }
  EXPECT_EQ(report.mismatches, 1u);
  ASSERT_GE(failures.size(), 1);
  EXPECT_NE(std::string(failures.GetTestPartResult(0).message()).find("crack on base edge"), std::string::npos)
      << failures.GetTestPartResult(0).message();
}

}  // namespace
}  // namespace cubist::test
