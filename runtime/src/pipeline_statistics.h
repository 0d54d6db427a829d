#pragma once
// What the device says it drew: a pipeline-statistics query around a frame's draws (patches
// into the control stage, vertices the evaluation stage ran, primitives that reached
// clipping), where the device offers pipelineStatisticsQuery.
#include <cstdint>
#include <optional>

#include "context.h"
#include "vk_handles.h"

namespace cubist::vk {

struct DrawnCounts {
  uint64_t inputPrimitives = 0;   // input assembly primitives (patches, or mesh triangles)
  uint64_t controlPatches = 0;    // patches into the tessellation control stage
  uint64_t evaluatedVertices = 0; // tessellation evaluation shader invocations
  uint64_t triangles = 0;         // primitives that reached clipping
};

class PipelineStatistics {
public:
  // Unavailable (every call a no-op, results() empty) without the device feature.
  explicit PipelineStatistics(const Device& device);
  bool available() const { return static_cast<bool>(pool_); }
  // Outside a render pass: resets the query. Inside: begin before the draws, end after.
  void reset(VkCommandBuffer cmd) const;
  void begin(VkCommandBuffer cmd) const;
  void end(VkCommandBuffer cmd) const;
  // After the frame's fence.
  std::optional<DrawnCounts> results() const;

private:
  VkDevice device_ = VK_NULL_HANDLE;
  UniqueQueryPool pool_;
};

}  // namespace cubist::vk
