// Headless rendering: draw into an offscreen sRGB colour + depth target, copy it to host
// memory, and hand back the pixels.
#include "offscreen.h"

#include "frame_timing.h"
#include "heat_legend.h"

#include <cstring>

#include "camera.h"
#include "cubist/engine/error.h"
#include "patch_capture.h"
#include "patch_mesh.h"
#include "pipeline.h"
#include "scene_renderer.h"

namespace cubist::vk {
namespace {

// RGBA8 sRGB: the attachment encodes the shaders' linear output, so the bytes read back
// are exactly what a PNG stores.
constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_SRGB;

void checkExtent(const Device& device, uint32_t width, uint32_t height) {
  uint32_t limit = device.limits().maxImageDimension2D;
  if (width == 0 || height == 0 || width > limit || height > limit)
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is out of range; width and height must be 1.." + std::to_string(limit));
}

}  // namespace

HeadlessGpu createHeadlessGpu(const runtime::GpuOptions& gpu) {
  HeadlessGpu result{Instance({}, gpu.validation, gpu.log), nullptr};
  std::vector<PhysicalDeviceInfo> devices = listPhysicalDevices(result.instance.get(), VK_NULL_HANDLE);
  result.device = std::make_unique<Device>(choosePhysicalDevice(devices, gpu.device), std::vector<const char*>{});
  return result;
}

OffscreenTarget::OffscreenTarget(const Device& device, VkExtent2D extent) : device_(&device), extent_(extent) {
  checkExtent(device, extent.width, extent.height);
  const VkFormat depthFormat = chooseDepthFormat(device.physical());
  color_ = createAttachment(device, kColorFormat, extent,
                            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                            VK_IMAGE_ASPECT_COLOR_BIT);
  depth_ = createAttachment(device, depthFormat, extent, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                            VK_IMAGE_ASPECT_DEPTH_BIT);
  pass_ = createRenderPass(device.get(), kColorFormat, depthFormat, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  framebuffer_ = createFramebuffer(device.get(), pass_.get(), color_.view.get(), depth_.view.get(), extent);
  readback_ = createBuffer(device, VkDeviceSize{extent.width} * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
}

void OffscreenTarget::record(VkCommandBuffer cmd, const std::function<void(VkCommandBuffer)>& draw, bool readback,
                             const std::function<void(VkCommandBuffer)>& after) const {
  VkClearValue clears[2];
  clears[0].color = kBackground;
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
  begin.renderPass = pass_.get();
  begin.framebuffer = framebuffer_.get();
  begin.renderArea = {{0, 0}, extent_};
  begin.clearValueCount = 2;
  begin.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  draw(cmd);
  vkCmdEndRenderPass(cmd);
  if (after) after(cmd);
  if (!readback) return;

  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent_.width, extent_.height, 1};
  vkCmdCopyImageToBuffer(cmd, color_.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer.get(), 1,
                         &region);
  // Make the copy visible to the host's read after the fence.
  VkMemoryBarrier toHost{};
  toHost.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  toHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0, nullptr, 0,
                       nullptr);
}

runtime::RgbaImage OffscreenTarget::pixels() const {
  runtime::RgbaImage image{extent_.width, extent_.height, std::vector<uint8_t>(readback_.size)};
  void* mapped = nullptr;
  CUBIST_VK(vkMapMemory, device_->get(), readback_.memory.get(), 0, readback_.size, 0, &mapped);
  std::memcpy(image.pixels.data(), mapped, image.pixels.size());
  vkUnmapMemory(device_->get(), readback_.memory.get());
  return image;
}

}  // namespace cubist::vk

namespace cubist::runtime {
namespace {

vk::FrameView frameView(const RenderOptions& options, const DrawMesh& mesh, const glm::vec4& morphWeights) {
  float aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
  return vk::FrameView{{options.width, options.height},
                       options.azimuthDegrees,
                       options.elevationDegrees,
                       options.distance.value_or(framingDistance(mesh.radius, aspect)),
                       options.wireframe,
                       options.color,
                       options.base,
                       options.tess,
                       options.displacement,
                       options.displacementScale,
                       morphWeights};
}

}  // namespace

RgbaImage renderOffscreen(const Asset& asset, const RenderOptions& options, const GpuOptions& gpu, FrameStats* stats) {
  // Reject a bad asset before touching Vulkan.
  DrawMesh mesh = buildDrawMesh(asset);
  std::optional<PatchMesh> patches;
  if (!options.base) patches = buildPatchMesh(asset);
  const vk::MorphSelection morph = vk::selectMorphTargets(asset, options.morph, "the asset");
  std::optional<HeatLegend> legend;
  if (isHeatColor(options.color)) legend = heatLegend(asset, options.color);
  vk::HeadlessGpu headless = vk::createHeadlessGpu(gpu);
  const vk::Device& device = *headless.device;
  vk::OffscreenTarget target(device, {options.width, options.height});
  vk::SceneRenderer renderer(device, asset, mesh, patches ? &*patches : nullptr, target.pass(),
                             options.tess.spacing, morph.targets, legend.has_value());
  const vk::FrameView view = frameView(options, mesh, morph.weights);
  const vk::PipelineStatistics counter(device);
  vk::PatchDrawStats drawn;
  const std::optional<vk::DrawnCounts> counts =
      vk::countedFrame(device, target, &counter, [&](VkCommandBuffer c) { drawn = renderer.record(c, view); }, true);
  if (stats) *stats = vk::frameStats(renderer, drawn, counts, options.base);
  RgbaImage image = target.pixels();
  if (legend) {
    drawHeatLegend(image, *legend, options.color);
    if (stats) stats->legend = legend;
  }
  return image;
}

TessCapture captureTessellation(const Asset& asset, const PatchMesh& patches, const RenderOptions& options,
                                const GpuOptions& gpu, uint32_t capacity) {
  DrawMesh mesh = buildDrawMesh(asset);
  const vk::MorphSelection morph = vk::selectMorphTargets(asset, options.morph, "the asset");
  vk::HeadlessGpu headless = vk::createHeadlessGpu(gpu);
  const vk::Device& device = *headless.device;
  vk::OffscreenTarget target(device, {options.width, options.height});
  vk::PatchRenderer renderer(device, patches, asset.displacement, target.pass(), options.tess.spacing,
                             vk::PatchVariant::Capture, capacity, morph.targets);
  const vk::FrameView view = frameView(options, mesh, morph.weights);
  TessCapture capture;
  renderer.resetCapture();
  device.submitAndWait([&](VkCommandBuffer cmd) {
    target.record(
        cmd,
        [&](VkCommandBuffer c) {
          VkViewport viewport{0.0f, 0.0f, static_cast<float>(options.width), static_cast<float>(options.height),
                              0.0f, 1.0f};
          VkRect2D scissor{{0, 0}, {options.width, options.height}};
          vkCmdSetViewport(c, 0, 1, &viewport);
          vkCmdSetScissor(c, 0, 1, &scissor);
          capture.stats = renderer.record(c, vk::patchConstants(mesh, view), false, options.tess.vertexBudget);
        },
        false, [&](VkCommandBuffer c) { renderer.recordCaptureBarrier(c); });
  });
  capture.vertices = renderer.readCapture(capture.written);
  return capture;
}

void listDevices(std::ostream& out, const GpuOptions& gpu) {
  vk::Instance instance({}, gpu.validation, gpu.log);
  std::vector<vk::PhysicalDeviceInfo> devices = vk::listPhysicalDevices(instance.get(), VK_NULL_HANDLE);
  const vk::PhysicalDeviceInfo& chosen = vk::choosePhysicalDevice(devices, "");
  for (const vk::PhysicalDeviceInfo& d : devices) {
    out << (d.handle == chosen.handle ? "* " : "  ") << d.index << ": " << d.name << " ("
        << vk::deviceTypeName(d.type) << ", Vulkan " << VK_API_VERSION_MAJOR(d.apiVersion) << '.'
        << VK_API_VERSION_MINOR(d.apiVersion) << '.' << VK_API_VERSION_PATCH(d.apiVersion)
        << (d.queueFamily ? "" : ", no graphics queue") << ")\n";
  }
}

}  // namespace cubist::runtime
