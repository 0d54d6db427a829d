#include "stats_overlay.h"

#include <algorithm>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

namespace cubist::vk {
namespace {

// The backend reports every call's result here; a failure ends the run as any other
// Vulkan failure does.
void checkBackendResult(VkResult result) {
  if (result != VK_SUCCESS) throw VulkanError("Dear ImGui's Vulkan backend", result);
}

UniqueDescriptorPool createFontPool(VkDevice device) {
  // The backend allocates one combined image sampler set, for its font texture.
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
  VkDescriptorPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;  // newer backends free their set
  info.maxSets = 1;
  info.poolSizeCount = 1;
  info.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateDescriptorPool, device, &info, nullptr, &pool);
  return UniqueDescriptorPool(device, pool);
}

}  // namespace

StatsOverlay::StatsOverlay(const Instance& instance, const Device& device, GLFWwindow* window, VkRenderPass pass,
                           uint32_t framesInFlight)
    : pool_(createFontPool(device.get())) {
  try {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    context_ = true;
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini in whatever folder the viewer was started from
    io.LogFilename = nullptr;
    // The overlay only shows text: the mouse stays the camera's, the cursor the window's.
    io.ConfigFlags |= ImGuiConfigFlags_NoMouse | ImGuiConfigFlags_NoMouseCursorChange;
    ImGui::StyleColorsDark();

    // Without its callbacks the platform backend only reads the window's size and the time;
    // the viewer's own callbacks (window.cpp) stay the only ones.
    if (!ImGui_ImplGlfw_InitForVulkan(window, false)) throw VulkanError("ImGui_ImplGlfw_InitForVulkan", VK_ERROR_UNKNOWN);
    platform_ = true;

    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = instance.get();
    info.PhysicalDevice = device.physical();
    info.Device = device.get();
    info.QueueFamily = device.queueFamily();
    info.Queue = device.queue();
    info.DescriptorPool = pool_.get();
    info.Subpass = 0;
    // The backend rewrites one vertex and index buffer per "image" in turn; with the frame
    // being recorded only after the fence of the one before the previous, framesInFlight
    // buffers are never rewritten while the device still reads them. (It needs at least 2.)
    info.MinImageCount = std::max(framesInFlight, 2u);
    info.ImageCount = info.MinImageCount;
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkBackendResult;
    if (!ImGui_ImplVulkan_Init(&info, pass)) throw VulkanError("ImGui_ImplVulkan_Init", VK_ERROR_UNKNOWN);
    renderer_ = true;

    device.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();  // the staging buffer, once the copy is done
  } catch (...) {
    shutdown();
    throw;
  }
}

StatsOverlay::~StatsOverlay() { shutdown(); }

void StatsOverlay::shutdown() {
  if (renderer_) ImGui_ImplVulkan_Shutdown();
  if (platform_) ImGui_ImplGlfw_Shutdown();
  if (context_) ImGui::DestroyContext();
  renderer_ = platform_ = context_ = false;
}

void StatsOverlay::record(VkCommandBuffer cmd, const std::vector<std::string>& lines) {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  constexpr float kMargin = 10.0f;
  ImGui::SetNextWindowPos(ImVec2(kMargin, kMargin), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.65f);  // the surface stays visible behind the numbers
  constexpr ImGuiWindowFlags kFlags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                      ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings |
                                      ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  if (ImGui::Begin("statistics", nullptr, kFlags))
    for (const std::string& line : lines) ImGui::TextUnformatted(line.c_str(), line.c_str() + line.size());
  ImGui::End();
  ImGui::Render();
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
}

}  // namespace cubist::vk
