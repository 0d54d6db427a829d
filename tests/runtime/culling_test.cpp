// Patch culling (patch_interface.h, cubistPatchCulled): the geometric tests on their own
// against brute force, and on the baked sample assets the images with culling on and off,
// from many cameras, bit for bit, while culling removes a fair share of the patches.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "camera.h"
#include "cubist/engine/asset.h"
#include "cubist/shaders/patch_interface.h"
#include "draw_mesh.h"
#include "frame_timing.h"
#include "offscreen.h"
#include "patch_mesh.h"
#include "pipeline_statistics.h"
#include "runtime_test_support.h"
#include "scene_renderer.h"

namespace cubist::test {
namespace {

const std::filesystem::path kOutput = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output";

glm::vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> normal;
  glm::vec3 v(normal(rng), normal(rng), normal(rng));
  return glm::normalize(v);
}

TEST(CullingGeometry, EyeComesBackFromTheViewProjection) {
  for (float azimuth : {0.0f, 35.0f, 170.0f, 300.0f})
    for (float elevation : {-89.95f, -30.0f, 0.0f, 60.0f}) {
      const runtime::OrbitCamera camera{glm::vec3(0.3f, -0.2f, 1.5f), azimuth, elevation, 4.0f};
      bool valid = false;
      const glm::vec3 eye = gpu::cubistEyePosition(runtime::viewProjection(camera, 1.6f, 1.0f), valid);
      ASSERT_TRUE(valid);
      EXPECT_LT(glm::length(eye - runtime::eyePosition(camera)), 1e-4f) << azimuth << ", " << elevation;
    }
}

TEST(CullingGeometry, BoxesOutsideTheFrustumAndOnlyThoseAreCulled) {
  const runtime::OrbitCamera camera{glm::vec3(0.0f), 0.0f, 0.0f, 5.0f};  // at +Z, looking down -Z
  const glm::mat4 vp = runtime::viewProjection(camera, 1.0f, 1.0f);
  const auto outside = [&](glm::vec3 lo, glm::vec3 hi) { return gpu::cubistBoxOutsideFrustum(vp, lo, hi); };
  EXPECT_FALSE(outside(glm::vec3(-0.5f), glm::vec3(0.5f)));                         // in view
  EXPECT_TRUE(outside(glm::vec3(-0.5f, -0.5f, 6.0f), glm::vec3(0.5f, 0.5f, 7.0f)));  // behind the eye
  EXPECT_TRUE(outside(glm::vec3(30.0f, -0.5f, -0.5f), glm::vec3(31.0f, 0.5f, 0.5f)));  // far to the right
  // Between the eye and the near plane (at distance 5 - 2 for a scene radius of 1) and behind it.
  EXPECT_TRUE(outside(glm::vec3(-0.5f, -0.5f, 2.5f), glm::vec3(0.5f, 0.5f, 6.0f)));
  EXPECT_FALSE(outside(glm::vec3(-0.5f, -0.5f, 1.0f), glm::vec3(0.5f, 0.5f, 6.0f)));  // reaching past it
  // Brute force: a box the test calls outside has no sampled point inside the clip volume.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-8.0f, 8.0f), size(0.01f, 3.0f);
  int culled = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const glm::vec3 lo(coordinate(rng), coordinate(rng), coordinate(rng));
    const glm::vec3 hi = lo + glm::vec3(size(rng), size(rng), size(rng));
    if (!outside(lo, hi)) continue;
    ++culled;
    std::uniform_real_distribution<float> t(0.0f, 1.0f);
    for (int k = 0; k < 64; ++k) {
      const glm::vec3 p = lo + (hi - lo) * glm::vec3(t(rng), t(rng), t(rng));
      const glm::vec4 c = vp * glm::vec4(p, 1.0f);
      const bool inside = c.w > 0.0f && std::abs(c.x) <= c.w && std::abs(c.y) <= c.w && c.z >= 0.0f && c.z <= c.w;
      ASSERT_FALSE(inside) << "a point of a culled box is in view";
    }
  }
  EXPECT_GT(culled, 1000);
}

TEST(CullingGeometry, PatchesFacingAwayHaveEveryNormalAwayFromTheEye) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f), size(0.01f, 1.0f), angle(0.0f, 1.4f), t(0.0f, 1.0f);
  const glm::vec3 eye(0.0f, 0.0f, 6.0f);
  int away = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const glm::vec3 lo(coordinate(rng), coordinate(rng), coordinate(rng));
    const glm::vec3 hi = lo + glm::vec3(size(rng), size(rng), size(rng));
    const glm::vec3 axis = randomUnit(rng);
    const float half = angle(rng);
    const glm::vec4 cone(axis, std::sin(half));
    if (!gpu::cubistFacesAway(eye, lo, hi, cone)) continue;
    ++away;
    for (int k = 0; k < 64; ++k) {
      const glm::vec3 x = lo + (hi - lo) * glm::vec3(t(rng), t(rng), t(rng));
      // A normal in the cone: the axis turned by up to the half angle towards a random side.
      const glm::vec3 side = glm::normalize(glm::cross(axis, randomUnit(rng)));
      const float turn = half * t(rng);
      const glm::vec3 n = std::cos(turn) * axis + std::sin(turn) * side;
      ASSERT_GT(glm::dot(x - eye, n), 0.0f) << "a triangle of a culled patch could face the eye";
    }
  }
  EXPECT_GT(away, 300);
  EXPECT_FALSE(gpu::cubistFacesAway(eye, glm::vec3(-1.0f), glm::vec3(1.0f), glm::vec4(0.0f, 0.0f, -1.0f, 2.0f)))
      << "no cone, no culling";
}

// One device for many frames: the images of an asset with culling on and off.
class CullingImages : public ::testing::TestWithParam<const char*> {
protected:
  static void SetUpTestSuite() { useTemporaryRuntimeDir(); }
};

TEST_P(CullingImages, AreIdenticalWithCullingOnAndOff) {
  const std::filesystem::path path = kOutput / (std::string(GetParam()) + ".cubist");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: the CubistSampleAsset fixture makes it";
  const Asset asset = readAsset(path);
  ASSERT_FALSE(asset.patchBounds.empty()) << "the bake writes patch bounds";
  const runtime::DrawMesh mesh = runtime::buildDrawMesh(asset);
  const runtime::PatchMesh patches = runtime::buildPatchMesh(asset);

  runtime::ValidationLog log;
  runtime::GpuOptions gpuOptions;
  gpuOptions.validation = true;
  gpuOptions.log = &log;
  vk::HeadlessGpu gpu = vk::createHeadlessGpu(gpuOptions);
  const vk::Device& device = *gpu.device;
  const VkExtent2D extent{320, 240};
  vk::OffscreenTarget target(device, extent);
  vk::SceneRenderer renderer(device, asset, mesh, &patches, target.pass(),
                             runtime::TessSpacing::FractionalOdd);
  const vk::PipelineStatistics counter(device);
  const float framed = runtime::framingDistance(mesh.radius, float(extent.width) / float(extent.height));

  const auto render = [&](const vk::FrameView& view, vk::PatchDrawStats& stats, uint64_t& controlPatches) {
    const std::optional<vk::DrawnCounts> counts =
        vk::countedFrame(device, target, &counter, [&](VkCommandBuffer c) { stats = renderer.record(c, view); }, true);
    controlPatches = counts ? counts->controlPatches : 0;
    return target.pixels();
  };

  uint64_t views = 0, culledPatches = 0, differing = 0;
  uint64_t closeViews = 0, closeCulled = 0;
  for (float distance : {framed, 0.3f * framed})
    for (float elevation : {-50.0f, 0.0f, 40.0f})
      for (float azimuth = 0.0f; azimuth < 360.0f; azimuth += 30.0f)
        for (float pixels : {12.0f, 3.0f}) {
          if (pixels < 12.0f && int(azimuth) % 90 != 0) continue;  // the fine levels at fewer cameras
          vk::FrameView view{extent, azimuth, elevation, distance, false, runtime::ColorMode::Shaded, false, {}};
          view.tess.uniformFarField = false;  // the tessellated patches are what culling skips
          view.tess.pixelsPerSegment = pixels;
          vk::PatchDrawStats on, off;
          uint64_t controlOn = 0, controlOff = 0;
          const runtime::RgbaImage culled = render(view, on, controlOn);
          view.tess.cull = false;
          const runtime::RgbaImage whole = render(view, off, controlOff);
          ++views;
          culledPatches += on.patchesCulled;
          EXPECT_EQ(off.patchesCulled, 0u);
          if (distance < framed) {
            ++closeViews;
            closeCulled += on.patchesCulled;
          }
          if (culled.pixels != whole.pixels) {
            ++differing;
            ADD_FAILURE() << GetParam() << ": culling changed the image at azimuth " << azimuth << ", elevation "
                          << elevation << ", distance " << distance << ", " << pixels << " px per edge";
          }
        }
  for (const std::string& m : log.messages) ADD_FAILURE() << m;
  const double share = double(culledPatches) / double(views * patches.records.size());
  const double closeShare = double(closeCulled) / double(closeViews * patches.records.size());
  std::cout << GetParam() << ": " << views << " views, " << differing << " images differ, " << share * 100.0
            << "% of the patches culled, " << closeShare * 100.0 << "% in the close views\n";
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(share, 0.15) << "culling should skip a fair share of the patches";
  EXPECT_GT(closeShare, 0.4) << "close views should also cull the patches out of view";
}

INSTANTIATE_TEST_SUITE_P(Assets, CullingImages, ::testing::Values("sample", "3holes", "genus2"));

}  // namespace
}  // namespace cubist::test
