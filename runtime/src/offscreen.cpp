// Headless rendering: draw into an offscreen sRGB colour + depth target, copy it to host
// memory, and hand back the pixels.
#include <cstring>
#include <iomanip>

#include "camera.h"
#include "context.h"
#include "cubist/engine/error.h"
#include "cubist/runtime/view.h"
#include "scene_renderer.h"

namespace cubist::runtime {
namespace {

// RGBA8 sRGB: the attachment encodes the shaders' linear output, so the bytes read back
// are exactly what a PNG stores.
constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_SRGB;

void checkExtent(const vk::Device& device, uint32_t width, uint32_t height) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(device.physical(), &props);
  uint32_t limit = props.limits.maxImageDimension2D;
  if (width == 0 || height == 0 || width > limit || height > limit)
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is out of range; width and height must be 1.." + std::to_string(limit));
}

void recordCopyToBuffer(VkCommandBuffer cmd, VkImage image, VkExtent2D extent, VkBuffer buffer) {
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
  // Make the copy visible to the host's read after the fence.
  VkMemoryBarrier toHost{};
  toHost.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  toHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0,
                       nullptr, 0, nullptr);
}

}  // namespace

RgbaImage renderOffscreen(const Asset& asset, const RenderOptions& options, const GpuOptions& gpu) {
  DrawMesh mesh = buildDrawMesh(asset);  // reject a bad asset before touching Vulkan
  vk::Instance instance({}, gpu.validation, gpu.log);
  std::vector<vk::PhysicalDeviceInfo> devices = vk::listPhysicalDevices(instance.get(), VK_NULL_HANDLE);
  vk::Device device(vk::choosePhysicalDevice(devices, gpu.device), {});
  checkExtent(device, options.width, options.height);

  const VkExtent2D extent{options.width, options.height};
  const VkFormat depthFormat = vk::chooseDepthFormat(device.physical());
  vk::Image color = vk::createAttachment(device, kColorFormat, extent,
                                         VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                         VK_IMAGE_ASPECT_COLOR_BIT);
  vk::Image depth = vk::createAttachment(device, depthFormat, extent, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                         VK_IMAGE_ASPECT_DEPTH_BIT);
  vk::UniqueRenderPass pass =
      vk::createRenderPass(device.get(), kColorFormat, depthFormat, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  vk::UniqueFramebuffer framebuffer =
      vk::createFramebuffer(device.get(), pass.get(), color.view.get(), depth.view.get(), extent);
  vk::SceneRenderer renderer(device, mesh, pass.get());

  const VkDeviceSize byteCount = VkDeviceSize{extent.width} * extent.height * 4;
  vk::Buffer readback = vk::createBuffer(device, byteCount, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                         VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);

  float aspect = static_cast<float>(extent.width) / static_cast<float>(extent.height);
  vk::FrameView view{extent, options.azimuthDegrees, options.elevationDegrees,
                     options.distance.value_or(framingDistance(mesh.radius, aspect)), options.wireframe,
                     options.color};
  device.submitAndWait([&](VkCommandBuffer cmd) {
    VkClearValue clears[2];
    clears[0].color = vk::kBackground;
    clears[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
    begin.renderPass = pass.get();
    begin.framebuffer = framebuffer.get();
    begin.renderArea = {{0, 0}, extent};
    begin.clearValueCount = 2;
    begin.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    renderer.record(cmd, view);
    vkCmdEndRenderPass(cmd);
    recordCopyToBuffer(cmd, color.image.get(), extent, readback.buffer.get());
  });

  RgbaImage image{extent.width, extent.height, std::vector<uint8_t>(byteCount)};
  void* mapped = nullptr;
  CUBIST_VK(vkMapMemory, device.get(), readback.memory.get(), 0, byteCount, 0, &mapped);
  std::memcpy(image.pixels.data(), mapped, image.pixels.size());
  vkUnmapMemory(device.get(), readback.memory.get());
  return image;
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
