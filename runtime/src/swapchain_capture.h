#pragma once
// A presented frame read back: the swapchain image copied into host memory by the commands
// that draw it (cubist-view --screenshot, cubist-edit's replay screenshots).
#include <cstring>
#include <utility>

#include "cubist/runtime/view.h"
#include "resources.h"

namespace cubist::vk {

// A presented image may not be touched again until it is acquired anew, so the copy is
// recorded with the frame.
class SwapchainCapture {
public:
  SwapchainCapture(const vk::Device& device, VkExtent2D extent, VkFormat format)
      : device_(&device), extent_(extent), bgra_(isBgra(format)),
        readback_(vk::createBuffer(device, VkDeviceSize{extent.width} * extent.height * 4,
                                   VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)) {}

  // The 8-bit four-channel formats whose bytes a PNG can take as they are (or with red and
  // blue swapped).
  static bool supports(VkFormat format) {
    switch (format) {
      case VK_FORMAT_B8G8R8A8_SRGB: case VK_FORMAT_B8G8R8A8_UNORM:
      case VK_FORMAT_R8G8B8A8_SRGB: case VK_FORMAT_R8G8B8A8_UNORM: return true;
      default: return false;
    }
  }

  // After the render pass, which leaves `image` in PRESENT_SRC and its colour writes ordered
  // before the transfer stage (createRenderPass's outgoing dependency): to TRANSFER_SRC, copy,
  // back to PRESENT_SRC for the presentation, which waits on the submission's semaphore.
  void record(VkCommandBuffer cmd, VkImage image) const {
    VkImageMemoryBarrier toCopy{};
    toCopy.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
    toCopy.srcAccessMask = 0;
    toCopy.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    toCopy.oldLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    toCopy.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    toCopy.srcQueueFamilyIndex = toCopy.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    toCopy.image = image;
    toCopy.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &toCopy);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer.get(), 1, &region);
    VkImageMemoryBarrier toPresent = toCopy;
    toPresent.srcAccessMask = 0;  // the copy only read the image
    toPresent.dstAccessMask = 0;
    toPresent.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    toPresent.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkBufferMemoryBarrier toHost{};
    toHost.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
    toHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    toHost.srcQueueFamilyIndex = toHost.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    toHost.buffer = readback_.buffer.get();
    toHost.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &toHost,
                         1, &toPresent);
  }

  // After the frame's fence: RGBA8 rows top to bottom, as a PNG stores them.
  runtime::RgbaImage pixels() const {
    runtime::RgbaImage result{extent_.width, extent_.height, std::vector<uint8_t>(readback_.size)};
    void* mapped = nullptr;
    CUBIST_VK(vkMapMemory, device_->get(), readback_.memory.get(), 0, readback_.size, 0, &mapped);
    std::memcpy(result.pixels.data(), mapped, result.pixels.size());
    vkUnmapMemory(device_->get(), readback_.memory.get());
    for (std::size_t i = 0; i < result.pixels.size(); i += 4) {
      if (bgra_) std::swap(result.pixels[i], result.pixels[i + 2]);
      result.pixels[i + 3] = 255;  // presented opaque (chooseCompositeAlpha prefers OPAQUE)
    }
    return result;
  }

private:
  static bool isBgra(VkFormat format) {
    return format == VK_FORMAT_B8G8R8A8_SRGB || format == VK_FORMAT_B8G8R8A8_UNORM;
  }
  const vk::Device* device_;
  VkExtent2D extent_;
  bool bgra_;
  vk::Buffer readback_;
};

}  // namespace cubist::vk
