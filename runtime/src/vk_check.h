#pragma once
// Every Vulkan call goes through CUBIST_VK, which throws VulkanError naming the call and
// the VkResult (e.g. "vkCreateDevice failed: VK_ERROR_INITIALIZATION_FAILED").
#include <stdexcept>

#include <vulkan/vulkan.h>

namespace cubist::vk {

// The enumerator's name, e.g. "VK_ERROR_DEVICE_LOST"; nullptr for a code it does not know
// (VulkanError then prints the number).
const char* resultName(VkResult result);

class VulkanError : public std::runtime_error {
public:
  VulkanError(const char* call, VkResult result);
  VkResult result() const { return result_; }

private:
  VkResult result_;
};

inline void check(VkResult result, const char* call) {
  if (result != VK_SUCCESS) throw VulkanError(call, result);
}

}  // namespace cubist::vk

// CUBIST_VK(vkCreateBuffer, device, &info, nullptr, &buffer)
#define CUBIST_VK(function, ...) ::cubist::vk::check(function(__VA_ARGS__), #function)
