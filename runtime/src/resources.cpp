#include "resources.h"

#include <cstring>
#include <utility>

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

namespace {

// Device memory of `properties` for `handle`, bound to it; `allocated` gets its size.
// `getRequirements` and `bind` are vkGet{Buffer,Image}MemoryRequirements and
// vkBind{Buffer,Image}Memory (named `bindName` in a failure).
template <typename Handle, typename GetRequirements, typename Bind>
UniqueMemory allocateBound(const Device& device, Handle handle, VkMemoryPropertyFlags properties,
                           GetRequirements getRequirements, Bind bind, const char* bindName,
                           VkDeviceSize& allocated) {
  VkMemoryRequirements req;
  getRequirements(device.get(), handle, &req);
  UniqueMemory memory = allocateMemory(device, req, properties);
  allocated = req.size;
  check(bind(device.get(), handle, memory.get(), 0), bindName);
  return memory;
}

}  // namespace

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
  result.memory = allocateBound(device, handle, properties, vkGetBufferMemoryRequirements, vkBindBufferMemory,
                                "vkBindBufferMemory", result.allocated);
  return result;
}

Buffer createStagingBuffer(const Device& device, std::span<const std::byte> bytes) {
  const VkDeviceSize size = bytes.size();
  Buffer staging = createBuffer(device, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  void* mapped = nullptr;
  CUBIST_VK(vkMapMemory, device.get(), staging.memory.get(), 0, size, 0, &mapped);
  std::memcpy(mapped, bytes.data(), bytes.size());
  vkUnmapMemory(device.get(), staging.memory.get());
  return staging;
}

Buffer createDeviceBuffer(const Device& device, std::span<const std::byte> bytes,
                          VkBufferUsageFlags usage) {
  const VkDeviceSize size = bytes.size();
  Buffer staging = createStagingBuffer(device, bytes);
  Buffer target = createBuffer(device, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                               VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  device.submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, size};
    vkCmdCopyBuffer(cmd, staging.buffer.get(), target.buffer.get(), 1, &region);
  });
  return target;
}

UniqueImageView createImageView(VkDevice device, VkImage image, VkFormat format, VkImageAspectFlags aspect,
                                VkImageViewType viewType, uint32_t levels, uint32_t layers) {
  VkImageViewCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  info.image = image;
  info.viewType = viewType;
  info.format = format;
  info.subresourceRange = {aspect, 0, levels, 0, layers};
  VkImageView view = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateImageView, device, &info, nullptr, &view);
  return UniqueImageView(device, view);
}

DeviceImage createDeviceImage(const Device& device, const ImageDesc& desc) {
  VkImageCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.extent.width, desc.extent.height, 1};
  info.mipLevels = desc.mipLevels;
  info.arrayLayers = desc.arrayLayers;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage handle = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateImage, device.get(), &info, nullptr, &handle);
  DeviceImage result;
  result.image = UniqueImage(device.get(), handle);
  result.memory = allocateBound(device, handle, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, vkGetImageMemoryRequirements,
                                vkBindImageMemory, "vkBindImageMemory", result.allocated);
  return result;
}

Image createAttachment(const Device& device, VkFormat format, VkExtent2D extent,
                       VkImageUsageFlags usage, VkImageAspectFlags aspect) {
  DeviceImage created = createDeviceImage(device, {format, extent, usage});
  Image result;
  result.image = std::move(created.image);
  result.memory = std::move(created.memory);
  result.format = format;
  result.extent = extent;
  result.view = createImageView(device.get(), result.image.get(), format, aspect);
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
