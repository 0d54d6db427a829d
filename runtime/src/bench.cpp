// cubist-view --bench: frame rates of the ACC pipelines against two baselines at uniform
// tessellation levels, all in one run on one device (see view.h, runBenchmark).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "camera.h"
#include "cubist/engine/asset.h"
#include "draw_mesh.h"
#include "offscreen.h"
#include "patch_mesh.h"
#include "patch_renderer.h"
#include "scene_renderer.h"

namespace cubist::runtime {
namespace {

// The ACC surface tessellated on the CPU exactly as the equal-spacing pipeline does at a
// uniform level N: per face an (N+1)^2 grid at (i/N, j/N), two triangles per cell.
struct PlainMesh {
  std::vector<SurfaceVertex> vertices;
  std::vector<uint32_t> indices;
};

PlainMesh pretessellate(const PatchMesh& patches, const Asset& asset, uint32_t level) {
  PlainMesh mesh;
  const uint32_t faces = static_cast<uint32_t>(patches.acc.patches.size());
  const uint32_t side = level + 1;
  mesh.vertices.reserve(std::size_t{faces} * side * side);
  mesh.indices.reserve(std::size_t{faces} * level * level * 6);
  std::vector<uint32_t> irregular(faces, 0);
  for (const gpu::PatchRecord& r : patches.records) irregular[r.face] = r.irregular;
  for (uint32_t face = 0; face < faces; ++face) {
    const uint32_t first = static_cast<uint32_t>(mesh.vertices.size());
    for (uint32_t j = 0; j <= level; ++j)
      for (uint32_t i = 0; i <= level; ++i) {
        AccSample s = evaluate(patches.acc, face, static_cast<float>(i) / static_cast<float>(level),
                               static_cast<float>(j) / static_cast<float>(level));
        mesh.vertices.push_back({s.position, s.normal, asset.base.quadSquare[face], irregular[face]});
      }
    for (uint32_t j = 0; j < level; ++j)
      for (uint32_t i = 0; i < level; ++i) {
        uint32_t a = first + j * side + i, b = a + 1, c = a + side + 1, d = a + side;
        for (uint32_t index : {a, b, c, a, c, d}) mesh.indices.push_back(index);
      }
  }
  return mesh;
}

template <typename T>
std::span<const std::byte> bytesOf(const std::vector<T>& v) {
  return std::as_bytes(std::span<const T>(v));
}

struct Timing {
  double fps = 0.0;
  uint32_t drawCalls = 0;
};

// Median frame rate of `timed` fence-timed frames after `warmup` untimed ones.
Timing timeFrames(const vk::Device& device, const vk::OffscreenTarget& target, const BenchOptions& options,
                  const std::function<uint32_t(VkCommandBuffer)>& draw) {
  std::vector<double> seconds;
  uint32_t drawCalls = 0;
  for (uint32_t frame = 0; frame < options.warmupFrames + options.timedFrames; ++frame) {
    auto start = std::chrono::steady_clock::now();
    device.submitAndWait([&](VkCommandBuffer cmd) {
      target.record(cmd, [&](VkCommandBuffer c) { drawCalls = draw(c); }, false);
    });
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (frame >= options.warmupFrames) seconds.push_back(elapsed);
  }
  std::sort(seconds.begin(), seconds.end());
  return {1.0 / seconds[seconds.size() / 2], drawCalls};
}

void setViewport(VkCommandBuffer cmd, VkExtent2D extent) {
  VkViewport viewport{0.0f, 0.0f, static_cast<float>(extent.width), static_cast<float>(extent.height), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

std::string mib(VkDeviceSize bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

}  // namespace

void runBenchmark(const Asset& asset, const BenchOptions& options, const GpuOptions& gpu, std::ostream& out) {
  DrawMesh framing = buildDrawMesh(asset);
  PatchMesh patches = buildPatchMesh(asset);
  vk::HeadlessGpu headless = vk::createHeadlessGpu(gpu);
  const vk::Device& device = *headless.device;
  const VkExtent2D extent{options.width, options.height};
  vk::OffscreenTarget target(device, extent);

  vk::PatchRenderer acc(device, patches, asset.displacement, target.pass(), TessSpacing::Equal, vk::PatchVariant::Acc);
  vk::PatchRenderer bilinear(device, patches, asset.displacement, target.pass(), TessSpacing::Equal,
                             vk::PatchVariant::Bilinear);
  vk::UniquePipelineLayout baseLayout = vk::createBaseLayout(device.get());
  vk::UniquePipeline basePipeline =
      vk::createGraphicsPipeline(device.get(), vk::baseSurfaceDesc(), baseLayout.get(), target.pass());

  float aspect = static_cast<float>(extent.width) / static_cast<float>(extent.height);
  vk::FrameView view{extent, options.azimuthDegrees, options.elevationDegrees,
                     framingDistance(framing.radius, aspect), false, ColorMode::Shaded, false, TessOptions{}};
  view.tess.vertexBudget = options.vertexBudget;
  const uint32_t faces = static_cast<uint32_t>(patches.acc.patches.size());
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(device.physical(), &props);

  out << "cubist-view --bench: " << faces << " faces (" << patches.regular.count << " Regular, "
      << patches.gregory.count << " Gregory), " << extent.width << "x" << extent.height << ", " << props.deviceName
      << ", equal spacing, " << options.vertexBudget << " vertices per patch draw, median of " << options.timedFrames << " fence-timed frames after " << options.warmupFrames
      << " warm-up frames\n\n";
  out << "| level | triangles | ACC fps | ACC Mtri/s | ACC draws | bilinear fps | bilinear Mtri/s | mesh fps | mesh "
         "Mtri/s | ACC / mesh | memory MiB: ACC / bilinear / mesh |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (uint32_t level : options.levels) {
    view.tess.uniformLevel = static_cast<float>(level);
    const double triangles = 2.0 * faces * level * level;
    gpu::PatchConstants constants = vk::patchConstants(framing, view);

    Timing accTime = timeFrames(device, target, options, [&](VkCommandBuffer cmd) {
      setViewport(cmd, extent);
      return acc.record(cmd, constants, false, view.tess.vertexBudget).drawCalls;
    });
    Timing bilinearTime = timeFrames(device, target, options, [&](VkCommandBuffer cmd) {
      setViewport(cmd, extent);
      return bilinear.record(cmd, constants, false, view.tess.vertexBudget).drawCalls;
    });

    PlainMesh plain = pretessellate(patches, asset, level);
    vk::Buffer vertices = vk::createDeviceBuffer(device, bytesOf(plain.vertices), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    vk::Buffer indices = vk::createDeviceBuffer(device, bytesOf(plain.indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    const gpu::DrawConstants baseConstants = vk::baseConstants(framing, view);
    Timing meshTime = timeFrames(device, target, options, [&](VkCommandBuffer cmd) {
      setViewport(cmd, extent);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, basePipeline.get());
      vkCmdPushConstants(cmd, baseLayout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(baseConstants), &baseConstants);
      VkDeviceSize offset = 0;
      VkBuffer vertexBuffer = vertices.buffer.get();
      vkCmdBindVertexBuffers(cmd, 0, 1, &vertexBuffer, &offset);
      vkCmdBindIndexBuffer(cmd, indices.buffer.get(), 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, static_cast<uint32_t>(plain.indices.size()), 1, 0, 0, 0);
      return 1u;
    });

    char row[512];
    std::snprintf(row, sizeof(row), "| %u | %.0f | %.2f | %.2f | %u | %.2f | %.2f | %.2f | %.2f | %.2f | %s / %s / %s |\n",
                  level, triangles, accTime.fps, triangles * accTime.fps * 1e-6, accTime.drawCalls, bilinearTime.fps,
                  triangles * bilinearTime.fps * 1e-6, meshTime.fps, triangles * meshTime.fps * 1e-6,
                  accTime.fps / meshTime.fps, mib(acc.deviceBytes()).c_str(), mib(bilinear.deviceBytes()).c_str(),
                  mib(vertices.allocated + indices.allocated).c_str());
    out << row << std::flush;
  }
}

}  // namespace cubist::runtime
