#pragma once
// Render passes and graphics pipelines, described by plain values.
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "vk_handles.h"

namespace cubist::vk {

// One colour + one depth attachment, both cleared; colour ends in `colorFinalLayout`
// (PRESENT_SRC_KHR for a swapchain, TRANSFER_SRC_OPTIMAL for read-back).
UniqueRenderPass createRenderPass(VkDevice device, VkFormat colorFormat, VkFormat depthFormat,
                                  VkImageLayout colorFinalLayout);

UniqueFramebuffer createFramebuffer(VkDevice device, VkRenderPass pass, VkImageView color,
                                    VkImageView depth, VkExtent2D extent);

// 32-bit specialization constants of one stage: (constant_id, value) pairs.
using SpecializationConstants = std::vector<std::pair<uint32_t, uint32_t>>;

struct DepthBias {
  float constantFactor = 0.0f;
  float slopeFactor = 0.0f;
};

// Everything that varies between the pipelines here; the rest is fixed: one colour
// attachment without blending, dynamic viewport and scissor, single sample.
struct PipelineDesc {
  std::span<const uint32_t> vertexSpirv;
  std::span<const uint32_t> fragmentSpirv;
  // Both or neither; with them the topology must be PATCH_LIST with patchControlPoints.
  std::span<const uint32_t> tessControlSpirv;
  std::span<const uint32_t> tessEvaluationSpirv;
  uint32_t patchControlPoints = 0;
  SpecializationConstants tessControlConstants;
  SpecializationConstants tessEvaluationConstants;
  SpecializationConstants fragmentConstants;
  VkPolygonMode polygonMode = VK_POLYGON_MODE_FILL;
  bool rasterizerDiscard = false;
  std::vector<VkVertexInputBindingDescription> bindings;
  std::vector<VkVertexInputAttributeDescription> attributes;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkCullModeFlags cullMode = VK_CULL_MODE_BACK_BIT;
  VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
  bool depthWrite = true;
  std::optional<DepthBias> depthBias;
};

UniquePipeline createGraphicsPipeline(VkDevice device, const PipelineDesc& desc,
                                      VkPipelineLayout layout, VkRenderPass pass);

UniqueDescriptorSetLayout createDescriptorSetLayout(VkDevice device,
                                                    std::span<const VkDescriptorSetLayoutBinding> bindings);

// One push-constant range of `pushSize` bytes for `pushStages`, and the given set layouts.
UniquePipelineLayout createPipelineLayout(VkDevice device, std::span<const VkDescriptorSetLayout> sets,
                                          VkShaderStageFlags pushStages, uint32_t pushSize);

}  // namespace cubist::vk
