#pragma once
// Move-only owners of Vulkan handles. Unique<Owner, T, Destroy> holds a handle created from
// `Owner` (a VkDevice or VkInstance) and calls Destroy(owner, handle, nullptr) once.
#include <utility>

#include <vulkan/vulkan.h>

namespace cubist::vk {

template <typename Owner, typename T, auto Destroy>
class Unique {
public:
  Unique() = default;
  Unique(Owner owner, T handle) : owner_(owner), handle_(handle) {}
  Unique(Unique&& other) noexcept
      : owner_(other.owner_), handle_(std::exchange(other.handle_, VK_NULL_HANDLE)) {}
  Unique& operator=(Unique&& other) noexcept {
    if (this != &other) {
      reset();
      owner_ = other.owner_;
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  Unique(const Unique&) = delete;
  Unique& operator=(const Unique&) = delete;
  ~Unique() { reset(); }

  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }
  void reset() {
    if (handle_ != VK_NULL_HANDLE) Destroy(owner_, handle_, nullptr);
    handle_ = VK_NULL_HANDLE;
  }

private:
  Owner owner_ = VK_NULL_HANDLE;
  T handle_ = VK_NULL_HANDLE;
};

template <typename T, auto Destroy>
using DeviceChild = Unique<VkDevice, T, Destroy>;

using UniqueBuffer = DeviceChild<VkBuffer, vkDestroyBuffer>;
using UniqueMemory = DeviceChild<VkDeviceMemory, vkFreeMemory>;
using UniqueImage = DeviceChild<VkImage, vkDestroyImage>;
using UniqueImageView = DeviceChild<VkImageView, vkDestroyImageView>;
using UniqueRenderPass = DeviceChild<VkRenderPass, vkDestroyRenderPass>;
using UniqueFramebuffer = DeviceChild<VkFramebuffer, vkDestroyFramebuffer>;
using UniqueShaderModule = DeviceChild<VkShaderModule, vkDestroyShaderModule>;
using UniquePipelineLayout = DeviceChild<VkPipelineLayout, vkDestroyPipelineLayout>;
using UniqueDescriptorSetLayout = DeviceChild<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using UniqueDescriptorPool = DeviceChild<VkDescriptorPool, vkDestroyDescriptorPool>;
using UniqueSampler = DeviceChild<VkSampler, vkDestroySampler>;
using UniqueQueryPool = DeviceChild<VkQueryPool, vkDestroyQueryPool>;
using UniquePipeline = DeviceChild<VkPipeline, vkDestroyPipeline>;
using UniqueCommandPool = DeviceChild<VkCommandPool, vkDestroyCommandPool>;
using UniqueSemaphore = DeviceChild<VkSemaphore, vkDestroySemaphore>;
using UniqueFence = DeviceChild<VkFence, vkDestroyFence>;
using UniqueSwapchain = DeviceChild<VkSwapchainKHR, vkDestroySwapchainKHR>;
using UniqueSurface = Unique<VkInstance, VkSurfaceKHR, vkDestroySurfaceKHR>;

}  // namespace cubist::vk
