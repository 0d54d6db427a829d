#include "scene_renderer.h"

#include <cstddef>

#include <glm/geometric.hpp>

#include "camera.h"
#include "cubist/shaders/draw_interface.h"
#include "cubist/shaders/embedded.h"

namespace cubist::vk {
namespace {

template <typename T>
std::span<const std::byte> bytesOf(const std::vector<T>& v) {
  return std::as_bytes(std::span<const T>(v));
}

UniquePipelineLayout createLayout(VkDevice device) {
  VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                            sizeof(gpu::DrawConstants)};
  VkPipelineLayoutCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  info.pushConstantRangeCount = 1;
  info.pPushConstantRanges = &range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  CUBIST_VK(vkCreatePipelineLayout, device, &info, nullptr, &layout);
  return UniquePipelineLayout(device, layout);
}

PipelineDesc surfaceDesc() {
  using runtime::SurfaceVertex;
  PipelineDesc desc;
  desc.vertexSpirv = shaders::base_vert();
  desc.fragmentSpirv = shaders::base_frag();
  desc.bindings = {{0, sizeof(SurfaceVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  desc.attributes = {
      {CUBIST_ATTRIB_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(SurfaceVertex, position)},
      {CUBIST_ATTRIB_NORMAL, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(SurfaceVertex, normal)},
      {CUBIST_ATTRIB_PATCH, 0, VK_FORMAT_R32_UINT, offsetof(SurfaceVertex, patch)},
  };
  // Push the surface slightly away from the camera so the wire lines, drawn with
  // LESS_OR_EQUAL at their true depth, win on visible faces. The slope term covers faces
  // seen edge-on; the constant term faces seen head-on.
  desc.depthBias = DepthBias{1.0f, 1.0f};
  return desc;
}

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

}  // namespace

SceneRenderer::SceneRenderer(const Device& device, const runtime::DrawMesh& mesh, VkRenderPass pass)
    : mesh_(mesh),
      surfaceVertices_(createDeviceBuffer(device, bytesOf(mesh.triangles), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT)),
      edgeVertices_(createDeviceBuffer(device, bytesOf(mesh.edges), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT)),
      layout_(createLayout(device.get())),
      surface_(createGraphicsPipeline(device.get(), surfaceDesc(), layout_.get(), pass)),
      wire_(createGraphicsPipeline(device.get(), wireDesc(), layout_.get(), pass)) {}

void SceneRenderer::record(VkCommandBuffer cmd, const FrameView& view) const {
  float aspect = static_cast<float>(view.extent.width) / static_cast<float>(view.extent.height);
  runtime::OrbitCamera camera{mesh_.center, view.azimuthDegrees, view.elevationDegrees, view.distance};

  gpu::DrawConstants constants{};
  constants.viewProjection = runtime::viewProjection(camera, aspect, mesh_.radius);
  constants.headlight = glm::vec4(headlightDirection(camera), 0.0f);
  constants.wireColor = glm::vec4(0.02f, 0.02f, 0.025f, 1.0f);
  constants.colorMode = view.color == runtime::ColorMode::Patches ? CUBIST_COLOR_PATCHES : CUBIST_COLOR_SHADED;

  VkViewport viewport{0.0f, 0.0f, static_cast<float>(view.extent.width),
                      static_cast<float>(view.extent.height), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, view.extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                     sizeof(constants), &constants);

  VkDeviceSize offset = 0;
  VkBuffer surfaceBuffer = surfaceVertices_.buffer.get();
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, surface_.get());
  vkCmdBindVertexBuffers(cmd, 0, 1, &surfaceBuffer, &offset);
  vkCmdDraw(cmd, static_cast<uint32_t>(mesh_.triangles.size()), 1, 0, 0);

  if (view.wireframe) {
    VkBuffer edgeBuffer = edgeVertices_.buffer.get();
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, wire_.get());
    vkCmdBindVertexBuffers(cmd, 0, 1, &edgeBuffer, &offset);
    vkCmdDraw(cmd, static_cast<uint32_t>(mesh_.edges.size()), 1, 0, 0);
  }
}

}  // namespace cubist::vk
