// cubist-view --bench: frame rates of the ACC pipelines against two baselines at uniform
// tessellation levels, all in one run on one device (see view.h, runBenchmark).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "camera.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/displacement_sampling.h"
#include "draw_mesh.h"
#include "frame_timing.h"
#include "offscreen.h"
#include "patch_mesh.h"
#include "patch_renderer.h"
#include "pipeline_statistics.h"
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
  namespace ds = displacement_sampling;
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
        const float u = static_cast<float>(i) / static_cast<float>(level);
        const float v = static_cast<float>(j) / static_cast<float>(level);
        AccSample s = evaluate(patches.acc, face, u, v);
        if (asset.displacement) {  // as the ACC pipeline draws it: displaced, with its own normals
          const float density = static_cast<float>(level);
          s.position = displacedPosition(asset, patches.acc, face, u, v, density);
          s.normal = displacedNormal(asset, patches.acc, face, u, v, density);
        }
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

using FrameFn = std::function<uint32_t(VkCommandBuffer)>;

// One frame: submitted alone and waited for on its fence; seconds of wall time.
double timeFrame(const vk::Device& device, const vk::OffscreenTarget& target, const FrameFn& draw,
                 uint32_t& drawCalls) {
  return vk::timeFrame(device, target, [&](VkCommandBuffer c) { drawCalls = draw(c); });
}

// One more frame of `draw`, untimed, with the pipeline statistics query around it: the
// triangles that reached clipping, as the device counts them (none without such queries).
std::optional<uint64_t> countTriangles(const vk::Device& device, const vk::OffscreenTarget& target,
                                       const vk::PipelineStatistics& counter, const FrameFn& draw) {
  const std::optional<vk::DrawnCounts> counts =
      vk::countedFrame(device, target, &counter, [&](VkCommandBuffer c) { draw(c); }, false);
  return counts ? std::optional<uint64_t>(counts->triangles) : std::nullopt;
}

using vk::median;
using vk::setViewport;

struct Timings {
  std::vector<double> fps;       // median per variant
  std::vector<uint32_t> drawCalls;
  double accOverMesh = 0.0;      // median over rounds of the ACC / mesh frame-rate ratio
};

// Warm-up frames of every variant, then rounds of one frame of each in turn, so that the
// variants share whatever else the machine is doing; medians over the rounds.
Timings timeInterleaved(const vk::Device& device, const vk::OffscreenTarget& target, const BenchOptions& options,
                        const std::vector<FrameFn>& variants, std::size_t acc, std::size_t mesh) {
  Timings result;
  result.drawCalls.resize(variants.size());
  for (uint32_t frame = 0; frame < options.warmupFrames; ++frame)
    for (std::size_t v = 0; v < variants.size(); ++v) timeFrame(device, target, variants[v], result.drawCalls[v]);
  std::vector<std::vector<double>> seconds(variants.size());
  std::vector<double> ratios;
  for (uint32_t round = 0; round < options.timedFrames; ++round) {
    for (std::size_t v = 0; v < variants.size(); ++v)
      seconds[v].push_back(timeFrame(device, target, variants[v], result.drawCalls[v]));
    ratios.push_back(seconds[mesh].back() / seconds[acc].back());
  }
  for (const std::vector<double>& s : seconds) result.fps.push_back(1.0 / median(s));
  result.accOverMesh = median(ratios);
  return result;
}

std::string mib(VkDeviceSize bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

// The table's preamble: what is measured, on what, and how.
void printHeader(std::ostream& out, const BenchOptions& options, const PatchMesh& patches, VkExtent2D extent,
                 const char* deviceName, bool displaced) {
  const uint32_t faces = static_cast<uint32_t>(patches.acc.patches.size());
  out << "cubist-view --bench: " << faces << " faces (" << patches.regular.count << " Regular, "
      << patches.gregory.count << " Gregory), " << extent.width << "x" << extent.height << ", " << deviceName
      << "; equal spacing, uniform levels, " << options.vertexBudget << " evaluated vertices per patch draw; ACC "
      << (displaced ? "with displacement (normals of the displaced surface per vertex)"
                    : "(the asset has no displacement)")
      << ", bilinear without, mesh = the same triangles pre-tessellated on the CPU"
      << (displaced ? " (displaced, the same normals)" : "") << "; median of " << options.timedFrames
      << " rounds of one fence-timed frame per variant, after " << options.warmupFrames
      << " warm-up rounds; ACC / mesh is the median of the per-round frame-rate ratios; culling off, so every "
         "patch is drawn; device triangles from a pipeline statistics query in one more, untimed frame per "
         "variant\n\n";
  out << "| level | triangles | ACC fps | ACC Mtri/s | ACC draws | bilinear fps | bilinear Mtri/s | mesh fps | mesh "
         "Mtri/s | ACC / mesh | ACC without displacement fps | memory MiB: ACC / bilinear / mesh | ACC patches "
         "drawn / culled | device triangles: ACC / bilinear / mesh |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

// Device memory of each variant: ACC, bilinear, and the pre-tessellated mesh.
struct VariantBytes {
  VkDeviceSize acc = 0;
  VkDeviceSize bilinear = 0;
  VkDeviceSize mesh = 0;
};

// What the untimed counting frames saw: the ACC variant's patches (as the CPU plans the draws)
// and each variant's triangles from the device's query.
struct VariantCounts {
  vk::PatchDrawStats acc;
  std::optional<uint64_t> accTriangles, bilinearTriangles, meshTriangles;
};

std::string countText(const std::optional<uint64_t>& count) { return count ? std::to_string(*count) : "-"; }

// One row of the table; `t` holds the variants in the order ACC, bilinear, bare ACC, mesh.
std::string tableRow(uint32_t level, double triangles, const Timings& t, bool displaced, const VariantBytes& bytes,
                     const VariantCounts& counts) {
  char row[640];
  std::snprintf(row, sizeof(row),
                "| %u | %.0f | %.2f | %.2f | %u | %.2f | %.2f | %.2f | %.2f | %.2f | %s | %s / %s / %s | %u / %u | "
                "%s / %s / %s |\n",
                level, triangles, t.fps[0], triangles * t.fps[0] * 1e-6, t.drawCalls[0], t.fps[1],
                triangles * t.fps[1] * 1e-6, t.fps[3], triangles * t.fps[3] * 1e-6, t.accOverMesh,
                displaced ? std::to_string(t.fps[2]).substr(0, std::to_string(t.fps[2]).find('.') + 3).c_str() : "-",
                mib(bytes.acc).c_str(), mib(bytes.bilinear).c_str(), mib(bytes.mesh).c_str(),
                counts.acc.patches - counts.acc.patchesCulled, counts.acc.patchesCulled,
                countText(counts.accTriangles).c_str(), countText(counts.bilinearTriangles).c_str(),
                countText(counts.meshTriangles).c_str());
  return row;
}

// The pre-tessellated mesh on the device, with the base pipeline that draws it.
struct PlainMeshDraw {
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  gpu::DrawConstants constants{};
  VkBuffer vertices = VK_NULL_HANDLE;
  VkBuffer indices = VK_NULL_HANDLE;
  uint32_t indexCount = 0;
};

uint32_t recordPlainMesh(VkCommandBuffer cmd, const PlainMeshDraw& draw) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw.pipeline);
  vkCmdPushConstants(cmd, draw.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                     sizeof(draw.constants), &draw.constants);
  VkDeviceSize offset = 0;
  VkBuffer vertexBuffer = draw.vertices;
  vkCmdBindVertexBuffers(cmd, 0, 1, &vertexBuffer, &offset);
  vkCmdBindIndexBuffer(cmd, draw.indices, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, draw.indexCount, 1, 0, 0, 0);
  return 1u;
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
      vk::createGraphicsPipeline(device.get(), vk::baseSurfaceDesc(CUBIST_COLOR_SHADED), baseLayout.get(), target.pass());

  float aspect = static_cast<float>(extent.width) / static_cast<float>(extent.height);
  vk::FrameView view{extent, options.azimuthDegrees, options.elevationDegrees,
                     framingDistance(framing.radius, aspect), false, ColorMode::Shaded, false, TessOptions{}};
  view.tess.vertexBudget = options.vertexBudget;
  view.tess.cull = false;  // every variant draws every patch, so that they draw the same triangles
  const uint32_t faces = static_cast<uint32_t>(patches.acc.patches.size());
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(device.physical(), &props);

  const bool displaced = acc.hasDisplacement();
  const vk::PipelineStatistics counter(device);
  printHeader(out, options, patches, extent, props.deviceName, displaced);
  for (uint32_t level : options.levels) {
    view.tess.uniformLevel = static_cast<float>(level);
    const double triangles = 2.0 * faces * level * level;
    gpu::PatchConstants constants = vk::patchConstants(framing, view);

    PlainMesh plain = pretessellate(patches, asset, level);
    vk::Buffer vertices = vk::createDeviceBuffer(device, bytesOf(plain.vertices), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    vk::Buffer indices = vk::createDeviceBuffer(device, bytesOf(plain.indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    const PlainMeshDraw meshDraw{basePipeline.get(), baseLayout.get(), vk::baseConstants(framing, view),
                                 vertices.buffer.get(), indices.buffer.get(),
                                 static_cast<uint32_t>(plain.indices.size())};
    gpu::PatchConstants bare = constants;
    bare.list.w &= ~CUBIST_PATCH_FLAG_DISPLACEMENT;
    const std::vector<FrameFn> variants = {
        [&](VkCommandBuffer cmd) {
          setViewport(cmd, extent);
          return acc.record(cmd, constants, false, view.tess.vertexBudget).drawCalls;
        },
        [&](VkCommandBuffer cmd) {
          setViewport(cmd, extent);
          return bilinear.record(cmd, bare, false, view.tess.vertexBudget).drawCalls;
        },
        [&](VkCommandBuffer cmd) {
          setViewport(cmd, extent);
          return acc.record(cmd, bare, false, view.tess.vertexBudget).drawCalls;
        },
        [&](VkCommandBuffer cmd) {
          setViewport(cmd, extent);
          return recordPlainMesh(cmd, meshDraw);
        }};
    const Timings t = timeInterleaved(device, target, options, variants, 0, 3);
    VariantCounts counts;
    counts.accTriangles = countTriangles(device, target, counter, [&](VkCommandBuffer cmd) {
      setViewport(cmd, extent);
      counts.acc = acc.record(cmd, constants, false, view.tess.vertexBudget);
      return counts.acc.drawCalls;
    });
    counts.bilinearTriangles = countTriangles(device, target, counter, variants[1]);
    counts.meshTriangles = countTriangles(device, target, counter, variants[3]);
    out << tableRow(level, triangles, t, displaced,
                    {acc.deviceBytes(), bilinear.deviceBytes(), vertices.allocated + indices.allocated}, counts)
        << std::flush;
  }
}

}  // namespace cubist::runtime
