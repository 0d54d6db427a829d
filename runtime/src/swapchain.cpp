#include "swapchain.h"

#include <algorithm>

#include "cubist/engine/error.h"

#include "pipeline.h"

namespace cubist::vk {

VkSurfaceFormatKHR chooseSurfaceFormat(VkPhysicalDevice physical, VkSurfaceKHR surface) {
  uint32_t count = 0;
  CUBIST_VK(vkGetPhysicalDeviceSurfaceFormatsKHR, physical, surface, &count, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(count);
  CUBIST_VK(vkGetPhysicalDeviceSurfaceFormatsKHR, physical, surface, &count, formats.data());
  if (formats.empty()) throw VulkanError("vkGetPhysicalDeviceSurfaceFormatsKHR (no formats)", VK_ERROR_FORMAT_NOT_SUPPORTED);
  for (const VkSurfaceFormatKHR& f : formats)
    if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
        f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
      return f;
  return formats.front();  // colours come out too dark, but the viewer still works
}

UniqueSemaphore createSemaphore(VkDevice device) {
  VkSemaphoreCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
  VkSemaphore semaphore = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateSemaphore, device, &info, nullptr, &semaphore);
  return UniqueSemaphore(device, semaphore);
}

UniqueFence createFence(VkDevice device, bool signalled) {
  VkFenceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  if (signalled) info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  VkFence fence = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateFence, device, &info, nullptr, &fence);
  return UniqueFence(device, fence);
}

namespace {

VkCompositeAlphaFlagBitsKHR chooseCompositeAlpha(VkCompositeAlphaFlagsKHR supported) {
  for (VkCompositeAlphaFlagBitsKHR bit : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
    if (supported & bit) return bit;
  return VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
}

}  // namespace

Swapchain::Swapchain(const Device& device, VkSurfaceKHR surface, VkSurfaceFormatKHR format,
                     VkFormat depthFormat, VkRenderPass pass, VkExtent2D framebufferSize, VkSwapchainKHR old,
                     bool transferSource) {
  VkSurfaceCapabilitiesKHR caps;
  CUBIST_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR, device.physical(), surface, &caps);
  if (transferSource && !(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT))
    throw InputError("this window system's swapchain images cannot be copied from (no TRANSFER_SRC usage)");
  extent_ = caps.currentExtent;
  if (extent_.width == UINT32_MAX) {  // the window system lets us choose
    extent_.width = std::clamp(framebufferSize.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(framebufferSize.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  uint32_t imageCount = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) imageCount = std::min(imageCount, caps.maxImageCount);

  VkSwapchainCreateInfoKHR info{};

  info.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
  info.surface = surface;
  info.minImageCount = imageCount;
  info.imageFormat = format.format;
  info.imageColorSpace = format.colorSpace;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  if (transferSource) info.imageUsage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = chooseCompositeAlpha(caps.supportedCompositeAlpha);
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always available; paces to the display
  info.clipped = VK_TRUE;
  info.oldSwapchain = old;
  VkSwapchainKHR handle = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateSwapchainKHR, device.get(), &info, nullptr, &handle);
  swapchain_ = UniqueSwapchain(device.get(), handle);

  uint32_t count = 0;
  CUBIST_VK(vkGetSwapchainImagesKHR, device.get(), handle, &count, nullptr);
  images_.resize(count);
  CUBIST_VK(vkGetSwapchainImagesKHR, device.get(), handle, &count, images_.data());

  depth_ = createAttachment(device, depthFormat, extent_, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                            VK_IMAGE_ASPECT_DEPTH_BIT);
  for (VkImage image : images_) {
    views_.push_back(createImageView(device.get(), image, format.format, VK_IMAGE_ASPECT_COLOR_BIT));
    framebuffers_.push_back(createFramebuffer(device.get(), pass, views_.back().get(), depth_.view.get(), extent_));
    renderDone_.push_back(createSemaphore(device.get()));
  }
}

void beginOneTimeCommands(VkCommandBuffer cmd) {
  CUBIST_VK(vkResetCommandBuffer, cmd, 0);
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  CUBIST_VK(vkBeginCommandBuffer, cmd, &begin);
}

void beginSwapchainPass(VkCommandBuffer cmd, VkRenderPass pass, const Swapchain& swapchain, uint32_t image,
                        VkClearColorValue background) {
  VkClearValue clears[2];
  clears[0].color = background;
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo passBegin{};
  passBegin.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
  passBegin.renderPass = pass;
  passBegin.framebuffer = swapchain.framebuffer(image);
  passBegin.renderArea = {{0, 0}, swapchain.extent()};
  passBegin.clearValueCount = 2;
  passBegin.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &passBegin, VK_SUBPASS_CONTENTS_INLINE);
}

bool submitAndPresent(const Device& device, VkCommandBuffer cmd, VkSemaphore imageReady, VkFence done,
                      const Swapchain& swapchain, uint32_t image) {
  VkSemaphore doneSemaphore = swapchain.renderDone(image);
  VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &imageReady;
  submit.pWaitDstStageMask = &waitStage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &doneSemaphore;
  CUBIST_VK(vkQueueSubmit, device.queue(), 1, &submit, done);

  VkSwapchainKHR swapchainHandle = swapchain.get();
  VkPresentInfoKHR present{};
  present.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &doneSemaphore;
  present.swapchainCount = 1;
  present.pSwapchains = &swapchainHandle;
  present.pImageIndices = &image;
  const VkResult result = vkQueuePresentKHR(device.queue(), &present);
  if (result == VK_ERROR_OUT_OF_DATE_KHR || result == VK_SUBOPTIMAL_KHR) return true;
  check(result, "vkQueuePresentKHR");
  return false;
}

}  // namespace cubist::vk
