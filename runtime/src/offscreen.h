#pragma once
// Headless Vulkan: an instance and device without a window, and an offscreen sRGB colour +
// depth target with a read-back buffer. Used by --headless rendering, the benchmark and the
// tests' captures.
#include <functional>
#include <memory>

#include "context.h"
#include "cubist/runtime/view.h"
#include "resources.h"

namespace cubist::vk {

struct HeadlessGpu {
  Instance instance;
  std::unique_ptr<Device> device;
};

HeadlessGpu createHeadlessGpu(const runtime::GpuOptions& gpu);

class OffscreenTarget {
public:
  // Throws InputError when the extent is out of the device's range.
  OffscreenTarget(const Device& device, VkExtent2D extent);

  VkRenderPass pass() const { return pass_.get(); }
  VkExtent2D extent() const { return extent_; }

  // Begins the render pass (cleared), runs `draw`, ends it; then `after` (outside the pass)
  // and, with `readback`, the copy of the colour image to the read-back buffer.
  void record(VkCommandBuffer cmd, const std::function<void(VkCommandBuffer)>& draw, bool readback,
              const std::function<void(VkCommandBuffer)>& after = {}) const;
  // The pixels of the last submitted frame that was recorded with `readback`.
  runtime::RgbaImage pixels() const;

private:
  const Device* device_;
  VkExtent2D extent_;
  Image color_;
  Image depth_;
  UniqueRenderPass pass_;
  UniqueFramebuffer framebuffer_;
  Buffer readback_;
};

}  // namespace cubist::vk
