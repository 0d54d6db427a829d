#include "pipeline.h"

#include "cubist/engine/error.h"
#include "vk_check.h"

namespace cubist::vk {

UniqueRenderPass createRenderPass(VkDevice device, VkFormat colorFormat, VkFormat depthFormat,
                                  VkImageLayout colorFinalLayout) {
  VkAttachmentDescription attachments[2]{};
  attachments[0].format = colorFormat;
  attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[0].finalLayout = colorFinalLayout;
  attachments[1] = attachments[0];
  attachments[1].format = depthFormat;
  attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;

  VkAttachmentReference colorRef{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depthRef{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &colorRef;
  subpass.pDepthStencilAttachment = &depthRef;

  // In: the previous frame's (or acquire's) use of the attachments must finish before we
  // clear them. Out: colour writes are visible to a following transfer (read-back); the
  // swapchain path orders presentation through its semaphore.
  VkSubpassDependency deps[2]{};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                         VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  deps[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;

  VkRenderPassCreateInfo info{};

  info.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
  info.attachmentCount = 2;
  info.pAttachments = attachments;
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = 2;
  info.pDependencies = deps;
  VkRenderPass pass = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateRenderPass, device, &info, nullptr, &pass);
  return UniqueRenderPass(device, pass);
}

UniqueFramebuffer createFramebuffer(VkDevice device, VkRenderPass pass, VkImageView color,
                                    VkImageView depth, VkExtent2D extent) {
  VkImageView views[2] = {color, depth};
  VkFramebufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
  info.renderPass = pass;
  info.attachmentCount = 2;
  info.pAttachments = views;
  info.width = extent.width;
  info.height = extent.height;
  info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateFramebuffer, device, &info, nullptr, &framebuffer);
  return UniqueFramebuffer(device, framebuffer);
}

namespace {

UniqueShaderModule createShaderModule(VkDevice device, std::span<const uint32_t> spirv) {
  VkShaderModuleCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  info.codeSize = spirv.size_bytes();
  info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateShaderModule, device, &info, nullptr, &module);
  return UniqueShaderModule(device, module);
}

// The packed 32-bit constants of one stage and the VkSpecializationInfo pointing at them.
struct Specialization {
  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> data;
  VkSpecializationInfo info{};
};

void fillSpecialization(Specialization& s, const SpecializationConstants& constants) {
  for (const auto& [id, value] : constants) {
    s.entries.push_back({id, static_cast<uint32_t>(s.data.size() * sizeof(uint32_t)), sizeof(uint32_t)});
    s.data.push_back(value);
  }
  s.info.mapEntryCount = static_cast<uint32_t>(s.entries.size());
  s.info.pMapEntries = s.entries.data();
  s.info.dataSize = s.data.size() * sizeof(uint32_t);
  s.info.pData = s.data.data();
}

// The shader stages of one pipeline with stable storage for what their infos point to
// (modules and specialization data); built in place and never moved.
struct ShaderStages {
  std::vector<UniqueShaderModule> modules;
  std::vector<VkPipelineShaderStageCreateInfo> infos;
  std::vector<Specialization> specializations;

  ShaderStages() { specializations.reserve(4); }
  ShaderStages(const ShaderStages&) = delete;
  ShaderStages& operator=(const ShaderStages&) = delete;

  void add(VkDevice device, VkShaderStageFlagBits stage, std::span<const uint32_t> spirv,
           const SpecializationConstants& constants) {
    modules.push_back(createShaderModule(device, spirv));
    VkPipelineShaderStageCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    info.stage = stage;
    info.module = modules.back().get();
    info.pName = "main";
    if (!constants.empty()) {
      Specialization& s = specializations.emplace_back();
      fillSpecialization(s, constants);
      info.pSpecializationInfo = &s.info;
    }
    infos.push_back(info);
  }
};

void addShaderStages(ShaderStages& stages, VkDevice device, const PipelineDesc& desc, bool tessellated) {
  stages.add(device, VK_SHADER_STAGE_VERTEX_BIT, desc.vertexSpirv, {});
  if (tessellated) {
    stages.add(device, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, desc.tessControlSpirv, desc.tessControlConstants);
    stages.add(device, VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, desc.tessEvaluationSpirv,
               desc.tessEvaluationConstants);
  }
  stages.add(device, VK_SHADER_STAGE_FRAGMENT_BIT, desc.fragmentSpirv, desc.fragmentConstants);
}

VkPipelineVertexInputStateCreateInfo vertexInputState(const PipelineDesc& desc) {
  VkPipelineVertexInputStateCreateInfo vertexInput{};
  vertexInput.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
  vertexInput.vertexBindingDescriptionCount = static_cast<uint32_t>(desc.bindings.size());
  vertexInput.pVertexBindingDescriptions = desc.bindings.data();
  vertexInput.vertexAttributeDescriptionCount = static_cast<uint32_t>(desc.attributes.size());
  vertexInput.pVertexAttributeDescriptions = desc.attributes.data();
  return vertexInput;
}

VkPipelineInputAssemblyStateCreateInfo inputAssemblyState(const PipelineDesc& desc) {
  VkPipelineInputAssemblyStateCreateInfo assembly{};
  assembly.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
  assembly.topology = desc.topology;
  return assembly;
}

VkPipelineTessellationStateCreateInfo tessellationState(const PipelineDesc& desc) {
  VkPipelineTessellationStateCreateInfo tessellation{};
  tessellation.sType = VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO;
  tessellation.patchControlPoints = desc.patchControlPoints;
  return tessellation;
}

VkPipelineViewportStateCreateInfo viewportState() {
  VkPipelineViewportStateCreateInfo viewport{};
  viewport.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  return viewport;
}

VkPipelineRasterizationStateCreateInfo rasterizationState(const PipelineDesc& desc) {
  VkPipelineRasterizationStateCreateInfo raster{};
  raster.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
  raster.polygonMode = desc.polygonMode;
  raster.rasterizerDiscardEnable = desc.rasterizerDiscard ? VK_TRUE : VK_FALSE;
  raster.cullMode = desc.cullMode;
  raster.frontFace = desc.frontFace;
  raster.depthBiasEnable = desc.depthBias ? VK_TRUE : VK_FALSE;
  if (desc.depthBias) {
    raster.depthBiasConstantFactor = desc.depthBias->constantFactor;
    raster.depthBiasSlopeFactor = desc.depthBias->slopeFactor;
  }
  raster.lineWidth = 1.0f;
  return raster;
}

VkPipelineMultisampleStateCreateInfo multisampleState() {
  VkPipelineMultisampleStateCreateInfo multisample{};
  multisample.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  return multisample;
}

VkPipelineDepthStencilStateCreateInfo depthStencilState(const PipelineDesc& desc) {
  VkPipelineDepthStencilStateCreateInfo depth{};
  depth.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
  depth.depthTestEnable = VK_TRUE;
  depth.depthWriteEnable = desc.depthWrite ? VK_TRUE : VK_FALSE;
  depth.depthCompareOp = desc.depthCompare;
  return depth;
}

// The fixed-function states of one pipeline as a value: each built by its own function from
// the description, the pointers between them set once the struct is in place.
struct PipelineStates {
  VkPipelineVertexInputStateCreateInfo vertexInput{};
  VkPipelineInputAssemblyStateCreateInfo assembly{};
  VkPipelineTessellationStateCreateInfo tessellation{};
  VkPipelineViewportStateCreateInfo viewport{};
  VkPipelineRasterizationStateCreateInfo raster{};
  VkPipelineMultisampleStateCreateInfo multisample{};
  VkPipelineDepthStencilStateCreateInfo depth{};
  VkPipelineColorBlendAttachmentState blendAttachment{};
  VkPipelineColorBlendStateCreateInfo blend{};
  VkDynamicState dynamicStates[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{};

  explicit PipelineStates(const PipelineDesc& desc)
      : vertexInput(vertexInputState(desc)),
        assembly(inputAssemblyState(desc)),
        tessellation(tessellationState(desc)),
        viewport(viewportState()),
        raster(rasterizationState(desc)),
        multisample(multisampleState()),
        depth(depthStencilState(desc)) {
    blendAttachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                     VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    blend.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
    blend.attachmentCount = 1;
    blend.pAttachments = &blendAttachment;
    dynamic.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO;
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamicStates;
  }
  PipelineStates(const PipelineStates&) = delete;
  PipelineStates& operator=(const PipelineStates&) = delete;
};

}  // namespace

UniquePipeline createGraphicsPipeline(VkDevice device, const PipelineDesc& desc,
                                      VkPipelineLayout layout, VkRenderPass pass) {
  const bool tessellated = !desc.tessControlSpirv.empty();
  CUBIST_ASSERT(tessellated == !desc.tessEvaluationSpirv.empty(), "tessellation needs both stages");
  CUBIST_ASSERT(tessellated == (desc.topology == VK_PRIMITIVE_TOPOLOGY_PATCH_LIST && desc.patchControlPoints > 0),
                "tessellation stages go with a patch list");
  ShaderStages stages;
  addShaderStages(stages, device, desc, tessellated);
  const PipelineStates states(desc);

  VkGraphicsPipelineCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
  info.stageCount = static_cast<uint32_t>(stages.infos.size());
  info.pStages = stages.infos.data();
  info.pVertexInputState = &states.vertexInput;
  info.pInputAssemblyState = &states.assembly;
  info.pTessellationState = tessellated ? &states.tessellation : nullptr;
  info.pViewportState = &states.viewport;
  info.pRasterizationState = &states.raster;
  info.pMultisampleState = &states.multisample;
  info.pDepthStencilState = &states.depth;
  info.pColorBlendState = &states.blend;
  info.pDynamicState = &states.dynamic;
  info.layout = layout;
  info.renderPass = pass;
  info.subpass = 0;
  VkPipeline pipeline = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateGraphicsPipelines, device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
  return UniquePipeline(device, pipeline);
}

UniqueDescriptorSetLayout createDescriptorSetLayout(VkDevice device,
                                                    std::span<const VkDescriptorSetLayoutBinding> bindings) {
  VkDescriptorSetLayoutCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  info.bindingCount = static_cast<uint32_t>(bindings.size());
  info.pBindings = bindings.data();
  VkDescriptorSetLayout layout = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateDescriptorSetLayout, device, &info, nullptr, &layout);
  return UniqueDescriptorSetLayout(device, layout);
}

UniquePipelineLayout createPipelineLayout(VkDevice device, std::span<const VkDescriptorSetLayout> sets,
                                          VkShaderStageFlags pushStages, uint32_t pushSize) {
  VkPushConstantRange range{pushStages, 0, pushSize};
  VkPipelineLayoutCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  info.setLayoutCount = static_cast<uint32_t>(sets.size());
  info.pSetLayouts = sets.data();
  info.pushConstantRangeCount = 1;
  info.pPushConstantRanges = &range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  CUBIST_VK(vkCreatePipelineLayout, device, &info, nullptr, &layout);
  return UniquePipelineLayout(device, layout);
}

}  // namespace cubist::vk
