#pragma once
// Instance (with optional validation), physical-device choice, and the logical device.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cubist/runtime/view.h"
#include "vk_check.h"
#include "vk_handles.h"

namespace cubist::vk {

class Instance {
public:
  // Validation is enabled only if VK_LAYER_KHRONOS_validation is installed; otherwise a
  // warning goes to `log` so a run that asked for it cannot pass silently.
  Instance(const std::vector<const char*>& extensions, bool validation, runtime::ValidationLog* log);
  Instance(Instance&& other) noexcept;
  Instance& operator=(Instance&&) = delete;
  Instance(const Instance&) = delete;
  ~Instance();

  VkInstance get() const { return instance_; }

private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
};

struct PhysicalDeviceInfo {
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  uint32_t index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t apiVersion = 0;
  // A queue family with graphics (and presentation to the surface, when one was given);
  // absent when the device has none, which makes it unusable here.
  std::optional<uint32_t> queueFamily;
};

std::vector<PhysicalDeviceInfo> listPhysicalDevices(VkInstance instance, VkSurfaceKHR surface);
const char* deviceTypeName(VkPhysicalDeviceType type);
// Throws InputError when nothing usable matches `selector` (see GpuOptions::device).
const PhysicalDeviceInfo& choosePhysicalDevice(const std::vector<PhysicalDeviceInfo>& devices,
                                               const std::string& selector);

class Device {
public:
  // Enables the optional features the patch pipelines and the benchmarks use (tessellation,
  // wireframe, storage writes from the evaluation stage, pipeline statistics queries) where
  // the device has them; features() says which it got.
  Device(const PhysicalDeviceInfo& physical, const std::vector<const char*>& extensions);
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device();

  VkDevice get() const { return device_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queueFamily_; }
  const VkPhysicalDeviceFeatures& features() const { return features_; }
  const VkPhysicalDeviceLimits& limits() const { return limits_; }
  VkCommandPool commandPool() const { return pool_; }

  // A memory type allowed by `typeBits` with all of `properties`; throws if none.
  uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags properties) const;
  // Records with `record` into a one-time command buffer, submits it and waits.
  void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

private:
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory_{};
  VkPhysicalDeviceFeatures features_{};
  VkPhysicalDeviceLimits limits_{};
};

}  // namespace cubist::vk
