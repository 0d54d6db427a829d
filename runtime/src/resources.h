#pragma once
// Buffers and images with their memory, owned together.
#include <cstddef>
#include <cstdint>
#include <span>

#include "context.h"

namespace cubist::vk {

// Device memory of the given properties for `requirements` (allocated, not yet bound).
UniqueMemory allocateMemory(const Device& device, const VkMemoryRequirements& requirements,
                            VkMemoryPropertyFlags properties);

struct Buffer {
  UniqueBuffer buffer;
  UniqueMemory memory;
  VkDeviceSize size = 0;
  VkDeviceSize allocated = 0;  // bytes of device memory behind it
};

Buffer createBuffer(const Device& device, VkDeviceSize size, VkBufferUsageFlags usage,
                    VkMemoryPropertyFlags properties);
// A device-local buffer holding `bytes`, filled through a staging copy (so it is fast on
// discrete GPUs and still correct where all memory is host memory, as on lavapipe).
Buffer createDeviceBuffer(const Device& device, std::span<const std::byte> bytes,
                          VkBufferUsageFlags usage);
// A host-visible, coherent TRANSFER_SRC buffer holding a copy of `bytes`.
Buffer createStagingBuffer(const Device& device, std::span<const std::byte> bytes);

struct Image {
  UniqueImage image;
  UniqueMemory memory;
  UniqueImageView view;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
};

// A single-sample 2D attachment (colour or depth, by `aspect`) in device-local memory.
Image createAttachment(const Device& device, VkFormat format, VkExtent2D extent,
                       VkImageUsageFlags usage, VkImageAspectFlags aspect);

UniqueImageView createImageView(VkDevice device, VkImage image, VkFormat format, VkImageAspectFlags aspect,
                                VkImageViewType viewType = VK_IMAGE_VIEW_TYPE_2D, uint32_t levels = 1,
                                uint32_t layers = 1);

// A single-sample, optimally tiled 2D image (mipmapped and layered as asked), starting UNDEFINED.
struct ImageDesc {
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
  VkImageUsageFlags usage = 0;
  uint32_t mipLevels = 1;
  uint32_t arrayLayers = 1;
};

// The image of `desc` bound to its own device-local memory (`allocated` bytes of it).
struct DeviceImage {
  UniqueImage image;
  UniqueMemory memory;
  VkDeviceSize allocated = 0;
};

DeviceImage createDeviceImage(const Device& device, const ImageDesc& desc);

// The first depth format the device can attach (depth-only formats, most precise first), so views
// need only the depth aspect.
VkFormat chooseDepthFormat(VkPhysicalDevice physical);

}  // namespace cubist::vk
