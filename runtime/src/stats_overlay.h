#pragma once
// The window's statistics overlay: lines of text in a small semi-transparent panel in the
// top-left corner, drawn with Dear ImGui (its GLFW and Vulkan backends) inside the frame's
// render pass, after the scene. It takes no input: the viewer's own keys and mouse drive
// the camera, and the overlay must never swallow them.
#include <string>
#include <vector>

#include "context.h"
#include "vk_handles.h"

struct GLFWwindow;

namespace cubist::vk {

class StatsOverlay {
public:
  // `pass` (subpass 0) is what the overlay's pipeline is built for; it and the device must
  // outlive the overlay. `framesInFlight`: how many frames may be recorded before the
  // first of them has finished, so that the backend keeps that many vertex buffers.
  StatsOverlay(const Instance& instance, const Device& device, GLFWwindow* window, VkRenderPass pass,
               uint32_t framesInFlight);
  ~StatsOverlay();
  StatsOverlay(const StatsOverlay&) = delete;
  StatsOverlay& operator=(const StatsOverlay&) = delete;

  // Inside the render pass, after the scene: lays out `lines` and records their draws.
  void record(VkCommandBuffer cmd, const std::vector<std::string>& lines);

private:
  UniqueDescriptorPool pool_;  // the font texture's descriptor set
  // Which of Dear ImGui's process-wide pieces were set up, so that a failure half-way
  // through the constructor undoes exactly those.
  bool context_ = false, platform_ = false, renderer_ = false;
  void shutdown();
};

}  // namespace cubist::vk
