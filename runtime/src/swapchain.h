#pragma once
// A FIFO swapchain with its depth buffer and framebuffers, rebuilt whole on resize.
#include <vector>

#include "resources.h"

namespace cubist::vk {

// An sRGB 8-bit format if the surface offers one (the shaders write linear colour).
VkSurfaceFormatKHR chooseSurfaceFormat(VkPhysicalDevice physical, VkSurfaceKHR surface);

class Swapchain {
public:
  // `framebufferSize` is used only where the surface leaves the extent to the application.
  // `old` (may be null) is retired by this one. `transferSource`: the images can also be copied
  // from (to read a presented frame back), InputError where the surface does not allow it;
  // off by default, as the usage can cost a GPU its colour compression.
  Swapchain(const Device& device, VkSurfaceKHR surface, VkSurfaceFormatKHR format, VkFormat depthFormat,
            VkRenderPass pass, VkExtent2D framebufferSize, VkSwapchainKHR old, bool transferSource = false);

  VkSwapchainKHR get() const { return swapchain_.get(); }
  VkExtent2D extent() const { return extent_; }
  VkImage image(uint32_t index) const { return images_[index]; }  // owned by the swapchain
  VkFramebuffer framebuffer(uint32_t image) const { return framebuffers_[image].get(); }
  // Signalled by the frame's submission, waited on by its presentation: one per image, so
  // a semaphore is never re-signalled while a present may still wait on it.
  VkSemaphore renderDone(uint32_t image) const { return renderDone_[image].get(); }

private:
  UniqueSwapchain swapchain_;
  VkExtent2D extent_{};
  std::vector<VkImage> images_;
  std::vector<UniqueImageView> views_;
  Image depth_;
  std::vector<UniqueFramebuffer> framebuffers_;
  std::vector<UniqueSemaphore> renderDone_;
};

UniqueSemaphore createSemaphore(VkDevice device);
UniqueFence createFence(VkDevice device, bool signalled);

// Resets `cmd` and begins it for one submission.
void beginOneTimeCommands(VkCommandBuffer cmd);
// Begins `pass` on swapchain image `image`, cleared to `background` and the far depth.
void beginSwapchainPass(VkCommandBuffer cmd, VkRenderPass pass, const Swapchain& swapchain, uint32_t image,
                        VkClearColorValue background);
// Submits `cmd` (waiting on `imageReady`, signalling `done` when finished) and presents `image`;
// true when the swapchain no longer matches the window and must be rebuilt.
bool submitAndPresent(const Device& device, VkCommandBuffer cmd, VkSemaphore imageReady, VkFence done,
                      const Swapchain& swapchain, uint32_t image);

}  // namespace cubist::vk
