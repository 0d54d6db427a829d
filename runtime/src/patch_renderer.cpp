#include "patch_renderer.h"

#include <algorithm>
#include <cstring>

#include "cubist/engine/error.h"
#include "cubist/shaders/embedded.h"

namespace cubist::vk {
namespace {

constexpr VkShaderStageFlags kPushStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT |
                                           VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT |
                                           VK_SHADER_STAGE_FRAGMENT_BIT;

// The capture buffer: a 16-byte header (count, capacity, padding) then the vertices.
constexpr VkDeviceSize kCaptureHeader = 16;

template <typename T>
std::span<const std::byte> bytesOf(const std::vector<T>& v) {
  return std::as_bytes(std::span<const T>(v));
}

std::span<const uint32_t> evaluationSpirv(PatchVariant variant, runtime::TessSpacing spacing) {
  const bool equal = spacing == runtime::TessSpacing::Equal;
  switch (variant) {
    case PatchVariant::Acc:
      return equal ? shaders::patch_equal_tese() : shaders::patch_tese();
    case PatchVariant::Capture:
      return equal ? shaders::patch_capture_equal_tese() : shaders::patch_capture_tese();
    case PatchVariant::Bilinear:
      CUBIST_ASSERT(equal, "the bilinear baseline is built for equal spacing only");
      return shaders::patch_bilinear_equal_tese();
  }
  return {};
}

// The descriptor set's bindings; the capture buffer's only for the Capture variant.
std::vector<VkDescriptorSetLayoutBinding> patchBindings(bool capture) {
  std::vector<VkDescriptorSetLayoutBinding> bindings = {
      {CUBIST_BINDING_POINTS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr},
      {CUBIST_BINDING_PATCHES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT,
       nullptr},
  };
  const VkShaderStageFlags tileStages = VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
  bindings.push_back({CUBIST_BINDING_TILES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, tileStages, nullptr});
  // The fragment stage reads the paint from it, per pixel.
  bindings.push_back({CUBIST_BINDING_TEXELS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                      VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr});
  if (capture)
    bindings.push_back({CUBIST_BINDING_CAPTURE, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                        VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, nullptr});
  return bindings;
}

// A pool for the one descriptor set of patchBindings(capture).
UniqueDescriptorPool createPatchPool(VkDevice device, bool capture) {
  VkDescriptorPoolSize poolSizes[1] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, capture ? 5u : 4u}};
  VkDescriptorPoolCreateInfo poolInfo{};
  poolInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = 1;
  poolInfo.pPoolSizes = poolSizes;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateDescriptorPool, device, &poolInfo, nullptr, &pool);
  return UniqueDescriptorPool(device, pool);
}

VkDescriptorSet allocateSet(VkDevice device, VkDescriptorPool pool, VkDescriptorSetLayout setLayout) {
  VkDescriptorSetAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &setLayout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  CUBIST_VK(vkAllocateDescriptorSets, device, &alloc, &set);
  return set;
}

// What the descriptor set points at (capture may be null when it has no capture binding).
struct PatchResources {
  VkBuffer points = VK_NULL_HANDLE;
  VkBuffer records = VK_NULL_HANDLE;
  VkBuffer capture = VK_NULL_HANDLE;
  const DisplacementTextures& textures;
};

void writePatchDescriptors(VkDevice device, VkDescriptorSet set,
                           const std::vector<VkDescriptorSetLayoutBinding>& bindings, const PatchResources& r) {
  const DisplacementTextures& t = r.textures;
  VkDescriptorBufferInfo buffers[5] = {{r.points, 0, VK_WHOLE_SIZE},
                                       {r.records, 0, VK_WHOLE_SIZE},
                                       {t.tiles.buffer.get(), 0, VK_WHOLE_SIZE},
                                       {r.capture, 0, VK_WHOLE_SIZE},
                                       {t.texels.buffer.get(), 0, VK_WHOLE_SIZE}};
  std::vector<VkWriteDescriptorSet> writes;
  for (const VkDescriptorSetLayoutBinding& binding : bindings) {
    VkWriteDescriptorSet write{};
    write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    write.dstSet = set;
    write.dstBinding = binding.binding;
    write.descriptorCount = 1;
    write.descriptorType = binding.descriptorType;
    switch (binding.binding) {
      case CUBIST_BINDING_POINTS: write.pBufferInfo = &buffers[0]; break;
      case CUBIST_BINDING_PATCHES: write.pBufferInfo = &buffers[1]; break;
      case CUBIST_BINDING_TILES: write.pBufferInfo = &buffers[2]; break;
      case CUBIST_BINDING_CAPTURE: write.pBufferInfo = &buffers[3]; break;
      case CUBIST_BINDING_TEXELS: write.pBufferInfo = &buffers[4]; break;
      default: CUBIST_ASSERT(false, "every binding is written");
    }
    writes.push_back(write);
  }
  vkUpdateDescriptorSets(device, static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
}

}  // namespace

PatchRenderer::PatchRenderer(const Device& device, const runtime::PatchMesh& mesh,
                             const std::optional<AssetDisplacement>& displacement, VkRenderPass pass,
                             runtime::TessSpacing spacing, PatchVariant variant, uint32_t captureCapacity,
                             const std::vector<const AssetMorphTarget*>& morphs, const AssetHeatMaps* heat,
                             const AssetPaint* paint)
    : device_(&device),
      mesh_(&mesh),
      displacement_(&displacement),
      morphs_(morphs),
      heat_(heat),
      spacing_(spacing),
      variant_(variant),
      points_(createDeviceBuffer(device, bytesOf(mesh.points), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT)),
      records_(createDeviceBuffer(device, bytesOf(mesh.records), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT)),
      captureCapacity_(captureCapacity),
      textures_(uploadDisplacement(device, variant == PatchVariant::Bilinear ? std::nullopt : displacement,
                                   variant == PatchVariant::Bilinear ? std::vector<const AssetMorphTarget*>{} : morphs,
                                   variant == PatchVariant::Bilinear ? nullptr : heat, paint)) {
  const VkPhysicalDeviceFeatures& features = device.features();
  if (!features.tessellationShader)
    throw InputError("the Vulkan device has no tessellation shaders; draw the flat base mesh with --base");
  const bool capture = variant == PatchVariant::Capture;
  if (capture) {
    CUBIST_ASSERT(features.vertexPipelineStoresAndAtomics, "capture needs vertexPipelineStoresAndAtomics");
    CUBIST_ASSERT(captureCapacity > 0, "capture needs a capacity");
    capture_ = createBuffer(device, kCaptureHeader + VkDeviceSize{captureCapacity} * sizeof(gpu::CapturedVertex),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                            VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  }

  const std::vector<VkDescriptorSetLayoutBinding> bindings = patchBindings(capture);
  setLayout_ = createDescriptorSetLayout(device.get(), bindings);
  pool_ = createPatchPool(device.get(), capture);
  VkDescriptorSetLayout setLayout = setLayout_.get();
  set_ = allocateSet(device.get(), pool_.get(), setLayout);
  writePatchDescriptors(device.get(), set_, bindings,
                        {points_.buffer.get(), records_.buffer.get(),
                         capture ? capture_.buffer.get() : VK_NULL_HANDLE, textures_});

  layout_ = createPipelineLayout(device.get(), std::span<const VkDescriptorSetLayout>(&setLayout, 1), kPushStages,
                                 sizeof(gpu::PatchConstants));

  pass_ = pass;
  lineMode_ = !capture && features.fillModeNonSolid;
}

void PatchRenderer::setPaint(const AssetPaint* paint) {
  const bool bilinear = variant_ == PatchVariant::Bilinear;
  textures_ = uploadDisplacement(*device_, bilinear ? std::nullopt : *displacement_,
                                 bilinear ? std::vector<const AssetMorphTarget*>{} : morphs_, bilinear ? nullptr : heat_,
                                 paint);
  // The tile words and the texels are new buffers; the other bindings stay.
  const VkDescriptorBufferInfo tiles{textures_.tiles.buffer.get(), 0, VK_WHOLE_SIZE};
  const VkDescriptorBufferInfo texels{textures_.texels.buffer.get(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet writes[2]{};
  for (int k = 0; k < 2; ++k) {
    writes[k].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[k].dstSet = set_;
    writes[k].dstBinding = k == 0 ? CUBIST_BINDING_TILES : CUBIST_BINDING_TEXELS;
    writes[k].descriptorCount = 1;
    writes[k].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[k].pBufferInfo = k == 0 ? &tiles : &texels;
  }
  vkUpdateDescriptorSets(device_->get(), 2, writes, 0, nullptr);
}

VkPipeline PatchRenderer::pipeline(int list, bool line, uint32_t colorMode, bool displaced) const {
  const uint32_t key = static_cast<uint32_t>(list) | (line ? 2u : 0u) | (displaced ? 16u : 0u) | (colorMode << 5);
  auto found = pipelines_.find(key);
  if (found != pipelines_.end()) return found->second.get();
  const uint32_t pointsPerList[2] = {kAccRegularPointCount, kAccGregoryPointCount};
  PipelineDesc desc;
  desc.vertexSpirv = shaders::patch_vert();
  desc.tessControlSpirv = shaders::patch_tesc();
  desc.tessEvaluationSpirv = evaluationSpirv(variant_, spacing_);
  desc.fragmentSpirv = line ? shaders::patch_wire_frag() : shaders::patch_frag();
  desc.tessControlConstants = {{CUBIST_SPEC_ODD_SPACING, spacing_ == runtime::TessSpacing::FractionalOdd ? 1u : 0u}};
  desc.tessEvaluationConstants = {{CUBIST_SPEC_DISPLACEMENT, displaced ? 1u : 0u},
                                  {CUBIST_SPEC_GREGORY, list == 1 ? 1u : 0u}};
  if (!line) desc.fragmentConstants = {{CUBIST_SPEC_COLOR_MODE, colorMode}};
  desc.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
  desc.patchControlPoints = pointsPerList[list];
  desc.rasterizerDiscard = variant_ == PatchVariant::Capture;
  // The evaluation stage emits (u, v) counter-clockwise; with Vulkan's upper-left domain
  // origin and du x dv pointing outward, front faces come out clockwise on screen.
  desc.frontFace = VK_FRONT_FACE_CLOCKWISE;
  if (line) {
    desc.polygonMode = VK_POLYGON_MODE_LINE;
    desc.depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;
    desc.depthWrite = false;
  } else {
    // As the base pass: pushed back a little so the wireframe lines win on visible faces.
    desc.depthBias = DepthBias{1.0f, 1.0f};
  }
  return pipelines_.emplace(key, createGraphicsPipeline(device_->get(), desc, layout_.get(), pass_))
      .first->second.get();
}

PatchRenderer::FramePlan PatchRenderer::plan(const gpu::PatchConstants& constants, uint32_t vertexBudget) const {
  FramePlan plan;
  plan.constants = constants;
  plan.constants.list.w = drawFlags(constants);
  const runtime::PatchList* lists[2] = {&mesh_->regular, &mesh_->gregory};
  for (int list = 0; list < 2; ++list)
    if (lists[list]->count > 0) {
      runtime::ListPlan planned = runtime::planListDraws(*mesh_, *lists[list], plan.constants, spacing_, vertexBudget);
      plan.ranges[list] = std::move(planned.ranges);
      plan.patches += lists[list]->count;
      plan.culled += planned.culled;
      plan.largestLevel = std::max(plan.largestLevel, planned.largestLevel);
    }
  return plan;
}

PatchDrawStats PatchRenderer::record(VkCommandBuffer cmd, const FramePlan& plan, bool wireframe) const {
  PatchDrawStats stats;
  stats.patches = plan.patches;
  stats.patchesCulled = plan.culled;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_, 0, nullptr);
  const runtime::PatchList* lists[2] = {&mesh_->regular, &mesh_->gregory};
  const gpu::PatchConstants& constants = plan.constants;
  const uint32_t flags = constants.list.w;
  const bool displaced = (flags & CUBIST_PATCH_FLAG_DISPLACEMENT) != 0;
  const std::vector<runtime::DrawRange>* ranges = plan.ranges;
  const int passes = wireframe && lineMode_ ? 2 : 1;
  for (int line = 0; line < passes; ++line) {
    for (int list = 0; list < 2; ++list) {
      const runtime::PatchList& patches = *lists[list];
      if (patches.count == 0) continue;
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline(list, line != 0, flags & 255u, displaced));
      gpu::PatchConstants pc = constants;
      pc.list = glm::uvec4(patches.firstPoint, patches.firstRecord, patches.pointsPerPatch, flags);
      vkCmdPushConstants(cmd, layout_.get(), kPushStages, 0, sizeof(pc), &pc);
      for (const runtime::DrawRange& range : ranges[list]) {
        vkCmdDraw(cmd, range.count * patches.pointsPerPatch, 1, range.first * patches.pointsPerPatch, 0);
        ++stats.drawCalls;
        stats.maxVerticesPerDraw = std::max(stats.maxVerticesPerDraw, range.estimatedVertices);
        stats.estimatedVertices += range.estimatedVertices;
      }
    }
  }
  return stats;
}

uint32_t PatchRenderer::drawFlags(const gpu::PatchConstants& constants) const {
  uint32_t flags = constants.list.w & ~(CUBIST_PATCH_FLAG_NORMAL_MODE | CUBIST_PATCH_FLAG_MORPH_WEIGHTS);
  if (!textures_.present) flags &= ~CUBIST_PATCH_FLAG_DISPLACEMENT;
  if (textures_.mode == DisplacementMode::Normal) flags |= CUBIST_PATCH_FLAG_NORMAL_MODE;
  if (textures_.hasMorphWeights) flags |= CUBIST_PATCH_FLAG_MORPH_WEIGHTS;
  // The bounds are of the ACC surface and the asset's own displacement: not of the bilinear
  // baseline, nor of a blend with morph targets.
  if (variant_ == PatchVariant::Bilinear || constants.morphWeights != glm::vec4(0.0f) || !mesh_->hasBounds)
    flags &= ~CUBIST_PATCH_FLAG_CULL;
  return flags;
}

void PatchRenderer::resetCapture() const {
  CUBIST_ASSERT(variant_ == PatchVariant::Capture, "not a capture renderer");
  void* mapped = nullptr;
  CUBIST_VK(vkMapMemory, device_->get(), capture_.memory.get(), 0, kCaptureHeader, 0, &mapped);
  const uint32_t header[4] = {0, captureCapacity_, 0, 0};
  std::memcpy(mapped, header, sizeof(header));
  vkUnmapMemory(device_->get(), capture_.memory.get());
}

void PatchRenderer::recordCaptureBarrier(VkCommandBuffer cmd) const {
  VkMemoryBarrier toHost{};
  toHost.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TESSELLATION_EVALUATION_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                       &toHost, 0, nullptr, 0, nullptr);
}

std::vector<gpu::CapturedVertex> PatchRenderer::readCapture(uint32_t& written) const {
  CUBIST_ASSERT(variant_ == PatchVariant::Capture, "not a capture renderer");
  void* mapped = nullptr;
  CUBIST_VK(vkMapMemory, device_->get(), capture_.memory.get(), 0, VK_WHOLE_SIZE, 0, &mapped);
  const auto* bytes = static_cast<const std::byte*>(mapped);
  std::memcpy(&written, bytes, sizeof(written));
  std::vector<gpu::CapturedVertex> vertices(std::min(written, captureCapacity_));
  std::memcpy(vertices.data(), bytes + kCaptureHeader, vertices.size() * sizeof(gpu::CapturedVertex));
  vkUnmapMemory(device_->get(), capture_.memory.get());
  return vertices;
}

VkDeviceSize PatchRenderer::deviceBytes() const {
  return points_.allocated + records_.allocated + capture_.allocated + textures_.deviceBytes();
}

}  // namespace cubist::vk
