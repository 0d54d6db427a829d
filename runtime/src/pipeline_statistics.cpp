#include "pipeline_statistics.h"

#include "vk_check.h"

namespace cubist::vk {
namespace {

// In the order the device writes them (ascending bit order of the flags).
constexpr VkQueryPipelineStatisticFlags kCounted =
    VK_QUERY_PIPELINE_STATISTIC_INPUT_ASSEMBLY_PRIMITIVES_BIT | VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT |
    VK_QUERY_PIPELINE_STATISTIC_TESSELLATION_CONTROL_SHADER_PATCHES_BIT |
    VK_QUERY_PIPELINE_STATISTIC_TESSELLATION_EVALUATION_SHADER_INVOCATIONS_BIT;

}  // namespace

PipelineStatistics::PipelineStatistics(const Device& device, uint32_t queries) : device_(device.get()) {
  if (!device.features().pipelineStatisticsQuery) return;
  VkQueryPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
  info.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
  info.queryCount = queries;
  info.pipelineStatistics = kCounted;
  VkQueryPool pool = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateQueryPool, device_, &info, nullptr, &pool);
  pool_ = UniqueQueryPool(device_, pool);
}

void PipelineStatistics::reset(VkCommandBuffer cmd, uint32_t index) const {
  if (pool_) vkCmdResetQueryPool(cmd, pool_.get(), index, 1);
}
void PipelineStatistics::begin(VkCommandBuffer cmd, uint32_t index) const {
  if (pool_) vkCmdBeginQuery(cmd, pool_.get(), index, 0);
}
void PipelineStatistics::end(VkCommandBuffer cmd, uint32_t index) const {
  if (pool_) vkCmdEndQuery(cmd, pool_.get(), index);
}

std::optional<DrawnCounts> PipelineStatistics::results(uint32_t index) const {
  if (!pool_) return std::nullopt;
  uint64_t values[4] = {};
  // WAIT costs nothing here: callers ask only after the fence of the submission that ended
  // the query, so the results are already there.
  const VkResult result = vkGetQueryPoolResults(device_, pool_.get(), index, 1, sizeof(values), values,
                                                sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
  if (result != VK_SUCCESS) return std::nullopt;
  // Bit order: input assembly primitives (1 << 1), clipping invocations (1 << 5), control
  // patches (1 << 8), evaluation invocations (1 << 9).
  return DrawnCounts{values[0], values[2], values[3], values[1]};
}

}  // namespace cubist::vk
