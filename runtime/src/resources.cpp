#include "resources.h"

#include <cstring>

namespace cubist::vk {

UniqueMemory allocateMemory(const Device& device, const VkMemoryRequirements& requirements,
                            VkMemoryPropertyFlags properties) {
  VkMemoryAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  alloc.allocationSize = requirements.size;
  alloc.memoryTypeIndex = device.memoryType(requirements.memoryTypeBits, properties);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  CUBIST_VK(vkAllocateMemory, device.get(), &alloc, nullptr, &memory);
  return UniqueMemory(device.get(), memory);
}

Buffer createBuffer(const Device& device, VkDeviceSize size, VkBufferUsageFlags usage,
                    VkMemoryPropertyFlags properties) {
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer handle = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateBuffer, device.get(), &info, nullptr, &handle);
  Buffer result{UniqueBuffer(device.get(), handle), {}, size};

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device.get(), handle, &req);
  result.memory = allocateMemory(device, req, properties);
  result.allocated = req.size;
  CUBIST_VK(vkBindBufferMemory, device.get(), handle, result.memory.get(), 0);
  return result;
}

Buffer createDeviceBuffer(const Device& device, std::span<const std::byte> bytes,
                          VkBufferUsageFlags usage) {
  const VkDeviceSize size = bytes.size();
  Buffer staging = createBuffer(device, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  void* mapped = nullptr;
  CUBIST_VK(vkMapMemory, device.get(), staging.memory.get(), 0, size, 0, &mapped);
  std::memcpy(mapped, bytes.data(), bytes.size());
  vkUnmapMemory(device.get(), staging.memory.get());

  Buffer target = createBuffer(device, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                               VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  device.submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, size};
    vkCmdCopyBuffer(cmd, staging.buffer.get(), target.buffer.get(), 1, &region);
  });
  return target;
}

UniqueImageView createImageView(VkDevice device, VkImage image, VkFormat format,
                                VkImageAspectFlags aspect) {
  VkImageViewCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  info.image = image;
  info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  info.format = format;
  info.subresourceRange = {aspect, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateImageView, device, &info, nullptr, &view);
  return UniqueImageView(device, view);
}

Image createAttachment(const Device& device, VkFormat format, VkExtent2D extent,
                       VkImageUsageFlags usage, VkImageAspectFlags aspect) {
  VkImageCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {extent.width, extent.height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage handle = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateImage, device.get(), &info, nullptr, &handle);
  Image result;
  result.image = UniqueImage(device.get(), handle);
  result.format = format;
  result.extent = extent;

  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device.get(), handle, &req);
  result.memory = allocateMemory(device, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  CUBIST_VK(vkBindImageMemory, device.get(), handle, result.memory.get(), 0);
  result.view = createImageView(device.get(), handle, format, aspect);
  return result;
}

VkFormat chooseDepthFormat(VkPhysicalDevice physical) {
  for (VkFormat format : {VK_FORMAT_D32_SFLOAT, VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D16_UNORM}) {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(physical, format, &props);
    if (props.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) return format;
  }
  throw VulkanError("depth format selection", VK_ERROR_FORMAT_NOT_SUPPORTED);
}

}  // namespace cubist::vk
