// The viewer's paint (--color paint) in-process on lavapipe: a renderer given the paint after it
// was built (the editor's Paint mode after a stroke, SceneRenderer::setPaint) draws exactly what
// a renderer built with it draws, and the paint shows (the image differs from the unpainted one).
#include <gtest/gtest.h>

#include <filesystem>

#include "cubist/engine/asset.h"
#include "camera.h"
#include "draw_mesh.h"
#include "frame_timing.h"
#include "offscreen.h"
#include "patch_mesh.h"
#include "runtime_test_support.h"
#include "scene_renderer.h"

namespace cubist {
namespace {

TEST(PaintView, PaintGivenAfterwardsDrawsAsPaintGivenAtTheStart) {
  test::useTemporaryRuntimeDir();
  const std::filesystem::path path = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/sample-painted.cubist";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: the CubistPaintedAsset fixture makes it";
  const Asset painted = readAsset(path);
  ASSERT_TRUE(painted.paint.has_value());
  Asset bare = painted;
  bare.paint.reset();
  const runtime::DrawMesh mesh = runtime::buildDrawMesh(painted);
  const runtime::PatchMesh patches = runtime::buildPatchMesh(painted);

  runtime::ValidationLog log;
  runtime::GpuOptions options;
  options.validation = true;
  options.log = &log;
  vk::HeadlessGpu gpu = vk::createHeadlessGpu(options);
  const vk::Device& device = *gpu.device;
  const VkExtent2D extent{320, 320};
  vk::OffscreenTarget target(device, extent);
  const float distance = runtime::framingDistance(mesh.radius, 1.0f);
  const vk::FrameView view{extent, 0.0f, 10.0f, distance, false, runtime::ColorMode::Paint, false, {}};
  const auto draw = [&](const vk::SceneRenderer& renderer) {
    vk::countedFrame(device, target, nullptr, [&](VkCommandBuffer c) { renderer.record(c, view); }, true);
    return target.pixels();
  };
  vk::SceneRenderer withPaint(device, painted, mesh, &patches, target.pass(), runtime::TessSpacing::FractionalOdd);
  vk::SceneRenderer later(device, bare, mesh, &patches, target.pass(), runtime::TessSpacing::FractionalOdd);
  const runtime::RgbaImage unpainted = draw(later);
  later.setPaint(&*painted.paint);
  const runtime::RgbaImage expected = draw(withPaint), given = draw(later);
  EXPECT_EQ(given.pixels, expected.pixels);
  std::size_t differing = 0;
  for (std::size_t k = 0; k < unpainted.pixels.size(); ++k) differing += unpainted.pixels[k] != expected.pixels[k];
  EXPECT_GT(differing, 1000u) << "the strokes show";
  later.setPaint(nullptr);  // and taken away again
  EXPECT_EQ(draw(later).pixels, unpainted.pixels);
  for (const std::string& m : log.messages) ADD_FAILURE() << m;
}

}  // namespace
}  // namespace cubist
