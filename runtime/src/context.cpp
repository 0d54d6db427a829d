#include "context.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <utility>

#include "cubist/engine/error.h"

namespace cubist::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool layerInstalled(const char* name) {
  uint32_t count = 0;
  CUBIST_VK(vkEnumerateInstanceLayerProperties, &count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  CUBIST_VK(vkEnumerateInstanceLayerProperties, &count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
  auto* log = static_cast<runtime::ValidationLog*>(user);
  const char* level = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
  // The layer's message already starts with the VUID and the objects involved.
  std::string line = std::string("validation ") + level + ": ";
  line += data->pMessage ? data->pMessage : "(no message)";
  log->messages.push_back(std::move(line));
  return VK_FALSE;  // never abort the call: the run reports and fails at exit instead
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo(runtime::ValidationLog* log) {
  VkDebugUtilsMessengerCreateInfoEXT info{};
  info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  info.pfnUserCallback = onDebugMessage;
  info.pUserData = log;
  return info;
}

}  // namespace

Instance::Instance(const std::vector<const char*>& extensions, bool validation,
                   runtime::ValidationLog* log) {
  CUBIST_ASSERT(!validation || log, "validation needs a log");
  std::vector<const char*> enabled = extensions;
  std::vector<const char*> layers;
  if (validation) {
    if (layerInstalled(kValidationLayer)) {
      layers.push_back(kValidationLayer);
      enabled.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    } else {
      log->messages.push_back(std::string("warning: validation requested but ") + kValidationLayer +
                              " is not installed");
      validation = false;
    }
  }

  VkApplicationInfo app{};

  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "cubist-view";
  app.pEngineName = "cubist";
  app.apiVersion = VK_API_VERSION_1_2;

  // Chained into the create info, the messenger also sees vkCreate/DestroyInstance.
  VkDebugUtilsMessengerCreateInfoEXT debugInfo = messengerInfo(log);
  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pNext = validation ? &debugInfo : nullptr;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(enabled.size());
  info.ppEnabledExtensionNames = enabled.data();
  VkResult result = vkCreateInstance(&info, nullptr, &instance_);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw InputError("no Vulkan driver found (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER); "
                     "install a Vulkan driver, e.g. Mesa's lavapipe for the CPU");
  check(result, "vkCreateInstance");

  if (validation) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    CUBIST_ASSERT(create, "VK_EXT_debug_utils was enabled but has no vkCreateDebugUtilsMessengerEXT");
    check(create(instance_, &debugInfo, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
  }
}

Instance::Instance(Instance&& other) noexcept
    : instance_(std::exchange(other.instance_, VK_NULL_HANDLE)),
      messenger_(std::exchange(other.messenger_, VK_NULL_HANDLE)) {}

Instance::~Instance() {
  if (messenger_ != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
}

const char* deviceTypeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

std::vector<PhysicalDeviceInfo> listPhysicalDevices(VkInstance instance, VkSurfaceKHR surface) {
  uint32_t count = 0;
  CUBIST_VK(vkEnumeratePhysicalDevices, instance, &count, nullptr);
  std::vector<VkPhysicalDevice> handles(count);
  CUBIST_VK(vkEnumeratePhysicalDevices, instance, &count, handles.data());

  std::vector<PhysicalDeviceInfo> devices;
  for (uint32_t i = 0; i < count; ++i) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(handles[i], &props);
    PhysicalDeviceInfo info{handles[i], i, props.deviceName, props.deviceType, props.apiVersion, {}};

    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(handles[i], &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(handles[i], &familyCount, families.data());
    for (uint32_t f = 0; f < familyCount && !info.queueFamily; ++f) {
      if (!(families[f].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
      VkBool32 present = VK_TRUE;
      if (surface != VK_NULL_HANDLE)
        CUBIST_VK(vkGetPhysicalDeviceSurfaceSupportKHR, handles[i], f, surface, &present);
      if (present) info.queueFamily = f;
    }
    devices.push_back(std::move(info));
  }
  return devices;
}

namespace {

// Lower is better: real GPUs with Vulkan 1.2 first, then CPU renderers (lavapipe).
int preference(const PhysicalDeviceInfo& d) {
  bool modern = d.apiVersion >= VK_API_VERSION_1_2;
  if (modern && d.type == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU) return 0;
  if (modern && d.type == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU) return 1;
  if (d.type == VK_PHYSICAL_DEVICE_TYPE_CPU) return 2;
  return 3;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

const PhysicalDeviceInfo& choosePhysicalDevice(const std::vector<PhysicalDeviceInfo>& devices,
                                               const std::string& selector) {
  if (devices.empty())
    throw InputError("no Vulkan device found; install a Vulkan driver, e.g. Mesa's lavapipe for the CPU");
  const PhysicalDeviceInfo* best = nullptr;
  bool numeric = !selector.empty() && std::all_of(selector.begin(), selector.end(), [](unsigned char c) {
    return std::isdigit(c) != 0;
  });
  for (const PhysicalDeviceInfo& d : devices) {
    bool matches = selector.empty() || (numeric ? std::to_string(d.index) == selector
                                                : lower(d.name).find(lower(selector)) != std::string::npos);
    if (!matches || !d.queueFamily) continue;
    if (!best || preference(d) < preference(*best)) best = &d;
  }
  if (!best) {
    std::string names;
    for (const PhysicalDeviceInfo& d : devices)
      names += (names.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
    throw InputError("no usable Vulkan device matches --device '" + selector + "' (devices: " + names +
                     "); choose one by index or name with --device");
  }
  return *best;
}

Device::Device(const PhysicalDeviceInfo& physical, const std::vector<const char*>& extensions)
    : physical_(physical.handle), queueFamily_(physical.queueFamily.value()) {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{};
  queueInfo.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  // The base-mesh passes need no optional feature; the patch pipelines want tessellation,
  // fillModeNonSolid (their wireframe), vertexPipelineStoresAndAtomics (the evaluation
  // stage's capture buffer in the tests) and pipelineStatisticsQuery (what a frame drew, for
  // the statistics and --bench-scene). Each is enabled where the device has it.
  VkPhysicalDeviceFeatures available{};
  vkGetPhysicalDeviceFeatures(physical_, &available);
  features_.tessellationShader = available.tessellationShader;
  features_.fillModeNonSolid = available.fillModeNonSolid;
  features_.vertexPipelineStoresAndAtomics = available.vertexPipelineStoresAndAtomics;
  features_.pipelineStatisticsQuery = available.pipelineStatisticsQuery;
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(physical_, &properties);
  limits_ = properties.limits;
  VkPhysicalDeviceFeatures features = features_;
  VkDeviceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  info.pEnabledFeatures = &features;
  CUBIST_VK(vkCreateDevice, physical_, &info, nullptr, &device_);
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);

  VkCommandPoolCreateInfo poolInfo{};

  poolInfo.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = queueFamily_;
  CUBIST_VK(vkCreateCommandPool, device_, &poolInfo, nullptr, &pool_);
}

Device::~Device() {
  // Everything created from the device is owned by objects destroyed before it; waiting
  // here covers work still in flight when an exception unwinds the frame loop.
  vkDeviceWaitIdle(device_);
  vkDestroyCommandPool(device_, pool_, nullptr);
  vkDestroyDevice(device_, nullptr);
}

uint32_t Device::memoryType(uint32_t typeBits, VkMemoryPropertyFlags properties) const {
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & properties) == properties)
      return i;
  throw VulkanError("memory type selection", VK_ERROR_OUT_OF_DEVICE_MEMORY);
}

void Device::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
  VkCommandBufferAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  alloc.commandPool = pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  CUBIST_VK(vkAllocateCommandBuffers, device_, &alloc, &cmd);
  struct Free {  // returns the buffer to the pool on every path
    VkDevice device;
    VkCommandPool pool;
    VkCommandBuffer cmd;
    ~Free() { vkFreeCommandBuffers(device, pool, 1, &cmd); }
  } freeCmd{device_, pool_, cmd};

  VkCommandBufferBeginInfo begin{};

  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  CUBIST_VK(vkBeginCommandBuffer, cmd, &begin);
  record(cmd);
  CUBIST_VK(vkEndCommandBuffer, cmd);

  VkFenceCreateInfo fenceInfo{};

  fenceInfo.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  VkFence fenceHandle = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateFence, device_, &fenceInfo, nullptr, &fenceHandle);
  UniqueFence fence(device_, fenceHandle);
  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  CUBIST_VK(vkQueueSubmit, queue_, 1, &submit, fenceHandle);
  CUBIST_VK(vkWaitForFences, device_, 1, &fenceHandle, VK_TRUE, UINT64_MAX);
}

}  // namespace cubist::vk
