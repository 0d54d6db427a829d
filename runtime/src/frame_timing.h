#pragma once
// What the benchmarks and the tests that draw many offscreen frames share: one frame
// submitted alone and waited for, timed or with the device's counts of what it drew.
#include <functional>
#include <optional>
#include <vector>

#include "offscreen.h"
#include "pipeline_statistics.h"

namespace cubist::vk {

using DrawFn = std::function<void(VkCommandBuffer)>;

void setViewport(VkCommandBuffer cmd, VkExtent2D extent);

// One frame of `draw` inside `target`'s pass, submitted alone and waited for on its fence;
// seconds of wall time.
double timeFrame(const Device& device, const OffscreenTarget& target, const DrawFn& draw);

// One frame of `draw`, untimed, with `counter`'s query around the draws (reset before the
// pass; none when null or unavailable); `readback` copies the pixels back (target.pixels()).
std::optional<DrawnCounts> countedFrame(const Device& device, const OffscreenTarget& target,
                                        const PipelineStatistics* counter, const DrawFn& draw, bool readback);

double median(std::vector<double> values);

}  // namespace cubist::vk
