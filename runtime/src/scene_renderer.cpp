#include "scene_renderer.h"

#include "uniform_surface.h"

#include <cstddef>

#include <glm/geometric.hpp>

#include "camera.h"
#include "cubist/shaders/draw_interface.h"
#include "cubist/engine/error.h"
#include "cubist/shaders/embedded.h"

namespace cubist::vk {
namespace {

template <typename T>
std::span<const std::byte> bytesOf(const std::vector<T>& v) {
  return std::as_bytes(std::span<const T>(v));
}

}  // namespace

UniquePipelineLayout createBaseLayout(VkDevice device) {
  return createPipelineLayout(device, {}, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                              sizeof(gpu::DrawConstants));
}

PipelineDesc baseSurfaceDesc(uint32_t colorMode) {
  using runtime::SurfaceVertex;
  PipelineDesc desc;
  desc.vertexSpirv = shaders::base_vert();
  desc.fragmentSpirv = shaders::base_frag();
  desc.fragmentConstants = {{CUBIST_SPEC_BASE_COLOR_MODE, colorMode}};
  desc.bindings = {{0, sizeof(SurfaceVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  desc.attributes = {
      {CUBIST_ATTRIB_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(SurfaceVertex, position)},
      {CUBIST_ATTRIB_NORMAL, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(SurfaceVertex, normal)},
      {CUBIST_ATTRIB_PATCH, 0, VK_FORMAT_R32_UINT, offsetof(SurfaceVertex, patch)},
      {CUBIST_ATTRIB_IRREGULAR, 0, VK_FORMAT_R32_UINT, offsetof(SurfaceVertex, irregular)},
  };
  // Push the surface slightly away from the camera so the wire lines, drawn with
  // LESS_OR_EQUAL at their true depth, win on visible faces. The slope term covers faces
  // seen edge-on; the constant term faces seen head-on.
  desc.depthBias = DepthBias{1.0f, 1.0f};
  return desc;
}

namespace {

PipelineDesc wireDesc() {
  PipelineDesc desc;
  desc.vertexSpirv = shaders::wire_vert();
  desc.fragmentSpirv = shaders::wire_frag();
  desc.bindings = {{0, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX}};
  desc.attributes = {{CUBIST_ATTRIB_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
  desc.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
  desc.cullMode = VK_CULL_MODE_NONE;
  desc.depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;
  desc.depthWrite = false;
  return desc;
}

// Towards the light: from the camera, but raised and moved to the left a little, as a
// key light would be. A light exactly at the eye lights faces turned equally far from the
// view direction (the two sides of a box seen corner-on) identically.
glm::vec3 headlightDirection(const runtime::OrbitCamera& camera) {
  glm::vec3 back = glm::normalize(runtime::eyePosition(camera) - camera.target);
  glm::vec3 right = glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), back);
  right = glm::length(right) > 1e-4f ? glm::normalize(right) : glm::vec3(1.0f, 0.0f, 0.0f);
  glm::vec3 up = glm::cross(back, right);
  return glm::normalize(back + 0.45f * up - 0.35f * right);
}

uint32_t baseColorMode(runtime::ColorMode mode) {
  switch (mode) {
    case runtime::ColorMode::Shaded: return CUBIST_COLOR_SHADED;
    case runtime::ColorMode::Patches: return CUBIST_COLOR_PATCHES;
    case runtime::ColorMode::Irregular: return CUBIST_COLOR_IRREGULAR;
    case runtime::ColorMode::Normals: return CUBIST_COLOR_NORMALS;
    case runtime::ColorMode::Angle:
    case runtime::ColorMode::Area:
    case runtime::ColorMode::Distance:
    case runtime::ColorMode::Paint: return CUBIST_COLOR_SHADED;  // the base mesh has no texels
  }
  return CUBIST_COLOR_SHADED;
}

uint32_t patchColorMode(runtime::ColorMode mode) {
  switch (mode) {
    case runtime::ColorMode::Shaded: return CUBIST_PATCH_COLOR_SHADED;
    case runtime::ColorMode::Patches: return CUBIST_PATCH_COLOR_PATCHES;
    case runtime::ColorMode::Irregular: return CUBIST_PATCH_COLOR_IRREGULAR;
    case runtime::ColorMode::Normals: return CUBIST_PATCH_COLOR_NORMALS;
    case runtime::ColorMode::Angle: return CUBIST_PATCH_COLOR_ANGLE;
    case runtime::ColorMode::Area: return CUBIST_PATCH_COLOR_AREA;
    case runtime::ColorMode::Distance: return CUBIST_PATCH_COLOR_DISTANCE;
    case runtime::ColorMode::Paint: return CUBIST_PATCH_COLOR_PAINT;
  }
  return CUBIST_PATCH_COLOR_SHADED;
}

}  // namespace

gpu::PatchConstants patchConstants(const runtime::DrawMesh& framing, const FrameView& view) {
  float aspect = static_cast<float>(view.extent.width) / static_cast<float>(view.extent.height);
  runtime::OrbitCamera camera{framing.center, view.azimuthDegrees, view.elevationDegrees, view.distance};
  gpu::PatchConstants pc{};
  pc.viewProjection = runtime::viewProjection(camera, aspect, framing.radius);
  pc.tess = glm::vec4(view.tess.uniformLevel.value_or(0.0f), view.tess.pixelsPerSegment,
                      static_cast<float>(view.extent.width), static_cast<float>(view.extent.height));
  pc.headlight = glm::vec4(headlightDirection(camera), view.displacementScale);
  pc.list = glm::uvec4(0u, 0u, 0u, patchColorMode(view.color) | (view.displacement ? CUBIST_PATCH_FLAG_DISPLACEMENT : 0u) |
                                       (view.tess.cull ? CUBIST_PATCH_FLAG_CULL : 0u));
  pc.morphWeights = view.morphWeights;
  return pc;
}

SceneRenderer::SceneRenderer(const Device& device, const Asset& asset, const runtime::DrawMesh& mesh,
                             const runtime::PatchMesh* patches, VkRenderPass pass, runtime::TessSpacing spacing,
                             const std::vector<const AssetMorphTarget*>& morphs, bool heatMaps)
    : mesh_(mesh),
      surfaceVertices_(createDeviceBuffer(device, bytesOf(mesh.triangles), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT)),
      edgeVertices_(createDeviceBuffer(device, bytesOf(mesh.edges), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT)),
      layout_(createBaseLayout(device.get())),
      device_(device.get()),
      pass_(pass),
      wire_(createGraphicsPipeline(device.get(), wireDesc(), layout_.get(), pass)) {
  if (patches)
    patches_.emplace(device, *patches, asset.displacement, pass, spacing, PatchVariant::Acc, 0, morphs,
                     heatMaps && asset.heatMaps ? &*asset.heatMaps : nullptr, asset.paint ? &*asset.paint : nullptr);
  patchMesh_ = patches;
  gpu_ = &device;
  asset_ = &asset;
}

void SceneRenderer::replaceBaseMesh(const runtime::DrawMesh& mesh) {
  mesh_ = mesh;
  surfaceVertices_ = createDeviceBuffer(*gpu_, bytesOf(mesh.triangles), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  edgeVertices_ = createDeviceBuffer(*gpu_, bytesOf(mesh.edges), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
}

void SceneRenderer::recolorBaseMesh(const std::vector<uint32_t>& trianglePatch) {
  CUBIST_ASSERT(3 * trianglePatch.size() == mesh_.triangles.size(), "one patch word a base triangle");
  for (std::size_t v = 0; v < mesh_.triangles.size(); ++v) mesh_.triangles[v].patch = trianglePatch[v / 3];
  surfaceVertices_ = createDeviceBuffer(*gpu_, bytesOf(mesh_.triangles), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
}

VkDeviceSize SceneRenderer::deviceBytes() const {
  if (!patches_) return baseDeviceBytes();
  VkDeviceSize bytes = patches_->deviceBytes();
  for (const auto& [key, draw] : uniform_) bytes += draw.vertices.allocated + draw.indices.allocated;
  return bytes;
}

const SceneRenderer::UniformDraw& SceneRenderer::uniformSurface(uint32_t level, bool displaced) const {
  const uint32_t key = level * 2 + (displaced ? 1u : 0u);
  auto found = uniform_.find(key);
  if (found != uniform_.end()) return found->second;
  const runtime::UniformSurface surface = runtime::tessellateUniform(*asset_, *patchMesh_, level, displaced);
  UniformDraw draw;
  draw.vertices = createDeviceBuffer(*gpu_, bytesOf(surface.vertices), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  draw.indexCount = static_cast<uint32_t>(surface.indices.size());
  if (surface.vertices.size() <= 65536) {
    const std::vector<uint16_t> narrow(surface.indices.begin(), surface.indices.end());
    draw.indices = createDeviceBuffer(*gpu_, bytesOf(narrow), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    draw.indexType = VK_INDEX_TYPE_UINT16;
  } else {
    draw.indices = createDeviceBuffer(*gpu_, bytesOf(surface.indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  }
  return uniform_.emplace(key, std::move(draw)).first->second;
}

runtime::FrameStats frameStats(const SceneRenderer& renderer, const PatchDrawStats& drawn,
                               const std::optional<DrawnCounts>& counts, bool base) {
  runtime::FrameStats stats;
  const runtime::PatchMesh* mesh = renderer.patchMesh();
  if (mesh && !base) {
    stats.regularPatches = mesh->regular.count;
    stats.gregoryPatches = mesh->gregory.count;
  }
  stats.patchesCulled = drawn.patchesCulled;
  stats.farFieldLevel = drawn.farFieldLevel;
  stats.drawCalls = drawn.drawCalls;
  stats.deviceBytes = base ? renderer.baseDeviceBytes() : renderer.deviceBytes();
  if (counts) {
    stats.deviceCounts = true;
    stats.controlPatches = counts->controlPatches;
    stats.evaluatedVertices = counts->evaluatedVertices;
    stats.triangles = counts->triangles;
  }
  return stats;
}

gpu::DrawConstants baseConstants(const runtime::DrawMesh& framing, const FrameView& view) {
  float aspect = static_cast<float>(view.extent.width) / static_cast<float>(view.extent.height);
  runtime::OrbitCamera camera{framing.center, view.azimuthDegrees, view.elevationDegrees, view.distance};
  gpu::DrawConstants constants{};
  constants.viewProjection = runtime::viewProjection(camera, aspect, framing.radius);
  constants.headlight = glm::vec4(headlightDirection(camera), 0.0f);
  constants.wireColor = glm::vec4(0.02f, 0.02f, 0.025f, 1.0f);
  constants.colorMode = view.packedColors ? CUBIST_COLOR_PACKED : baseColorMode(view.color);
  return constants;
}

PatchDrawStats SceneRenderer::record(VkCommandBuffer cmd, const FrameView& view) const {
  const gpu::DrawConstants constants = baseConstants(mesh_, view);

  VkViewport viewport{static_cast<float>(view.origin.x), static_cast<float>(view.origin.y),
                      static_cast<float>(view.extent.width), static_cast<float>(view.extent.height), 0.0f, 1.0f};
  VkRect2D scissor{view.origin, view.extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  const auto bindSurfacePipeline = [&] {
    vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(constants), &constants);
    auto surface = surfaces_.find(constants.colorMode);
    if (surface == surfaces_.end())
      surface = surfaces_
                    .emplace(constants.colorMode, createGraphicsPipeline(device_, baseSurfaceDesc(constants.colorMode),
                                                                         layout_.get(), pass_))
                    .first;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, surface->second.get());
  };
  VkDeviceSize offset = 0;
  if (!view.base) {
    CUBIST_ASSERT(patches_.has_value(), "the ACC surface needs the patch renderer");
    const PatchRenderer::FramePlan plan = patches_->plan(patchConstants(mesh_, view), view.tess.vertexBudget);
    const bool displaced = (plan.constants.list.w & CUBIST_PATCH_FLAG_DISPLACEMENT) != 0;
    // The far field's vertices carry no heat values or face coordinates: a texel colouring
    // always tessellates.
    if (view.tess.uniformFarField && !view.tess.uniformLevel && !view.wireframe && !runtime::isTexelColor(view.color) &&
        view.morphWeights == glm::vec4(0.0f) && (!displaced || view.displacementScale == 1.0f)) {
      if (const uint32_t level = runtime::farFieldLevel(plan.largestLevel); level > 0) {
        const UniformDraw& draw = uniformSurface(level, displaced);
        bindSurfacePipeline();
        VkBuffer vertices = draw.vertices.buffer.get();
        vkCmdBindVertexBuffers(cmd, 0, 1, &vertices, &offset);
        vkCmdBindIndexBuffer(cmd, draw.indices.buffer.get(), 0, draw.indexType);
        vkCmdDrawIndexed(cmd, draw.indexCount, 1, 0, 0, 0);
        PatchDrawStats stats;
        stats.drawCalls = 1;
        stats.patches = static_cast<uint32_t>(patchMesh_->records.size());
        stats.farFieldLevel = level;
        return stats;
      }
    }
    return patches_->record(cmd, plan, view.wireframe);
  }
  bindSurfacePipeline();
  VkBuffer surfaceBuffer = surfaceVertices_.buffer.get();
  vkCmdBindVertexBuffers(cmd, 0, 1, &surfaceBuffer, &offset);
  vkCmdDraw(cmd, static_cast<uint32_t>(mesh_.triangles.size()), 1, 0, 0);
  PatchDrawStats stats;  // no patches: only the draw calls count
  stats.drawCalls = 1;

  if (view.wireframe) {
    VkBuffer edgeBuffer = edgeVertices_.buffer.get();
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, wire_.get());
    vkCmdBindVertexBuffers(cmd, 0, 1, &edgeBuffer, &offset);
    vkCmdDraw(cmd, static_cast<uint32_t>(mesh_.edges.size()), 1, 0, 0);
    ++stats.drawCalls;
  }
  return stats;
}

}  // namespace cubist::vk
