#include "frame_timing.h"

#include <algorithm>
#include <chrono>

namespace cubist::vk {

void setViewport(VkCommandBuffer cmd, VkExtent2D extent) {
  VkViewport viewport{0.0f, 0.0f, static_cast<float>(extent.width), static_cast<float>(extent.height), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

double timeFrame(const Device& device, const OffscreenTarget& target, const DrawFn& draw) {
  const auto start = std::chrono::steady_clock::now();
  device.submitAndWait([&](VkCommandBuffer cmd) { target.record(cmd, draw, false); });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::optional<DrawnCounts> countedFrame(const Device& device, const OffscreenTarget& target,
                                        const PipelineStatistics* counter, const DrawFn& draw, bool readback) {
  device.submitAndWait([&](VkCommandBuffer cmd) {
    if (counter) counter->reset(cmd);
    target.record(
        cmd,
        [&](VkCommandBuffer c) {
          if (counter) counter->begin(c);
          draw(c);
          if (counter) counter->end(c);
        },
        readback);
  });
  return counter ? counter->results() : std::nullopt;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace cubist::vk
