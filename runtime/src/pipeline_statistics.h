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
  // Unavailable (every call a no-op, results() empty) without the device feature. `queries`:
  // one per frame that may be in flight at once (the window), so that a frame's counts are
  // read after its own fence while the next frame already counts into another query.
  explicit PipelineStatistics(const Device& device, uint32_t queries = 1);
  bool available() const { return static_cast<bool>(pool_); }
  // Outside a render pass: resets query `index`. Inside: begin before the draws, end after.
  void reset(VkCommandBuffer cmd, uint32_t index = 0) const;
  void begin(VkCommandBuffer cmd, uint32_t index = 0) const;
  void end(VkCommandBuffer cmd, uint32_t index = 0) const;
  // After the fence of the submission that ended query `index`.
  std::optional<DrawnCounts> results(uint32_t index = 0) const;

private:
  VkDevice device_ = VK_NULL_HANDLE;
  UniqueQueryPool pool_;
};

}  // namespace cubist::vk
