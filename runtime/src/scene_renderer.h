#pragma once
// Draws the asset's base mesh into a render pass: the shaded (or patch-coloured) surface,
// then optionally the quad-edge wireframe. Owns the vertex buffers and both pipelines.
#include "cubist/runtime/view.h"
#include "draw_mesh.h"
#include "pipeline.h"
#include "resources.h"

namespace cubist::vk {

struct FrameView {
  VkExtent2D extent{};
  float azimuthDegrees = 0.0f;
  float elevationDegrees = 0.0f;
  float distance = 1.0f;
  bool wireframe = false;
  runtime::ColorMode color = runtime::ColorMode::Shaded;
};

class SceneRenderer {
public:
  // `pass` must stay alive while the renderer does; pipelines are built for it.
  SceneRenderer(const Device& device, const runtime::DrawMesh& mesh, VkRenderPass pass);

  // Records into `cmd`, inside a render pass begun on a framebuffer of `view.extent`.
  void record(VkCommandBuffer cmd, const FrameView& view) const;

  const runtime::DrawMesh& mesh() const { return mesh_; }

private:
  runtime::DrawMesh mesh_;
  Buffer surfaceVertices_;
  Buffer edgeVertices_;
  UniquePipelineLayout layout_;
  UniquePipeline surface_;
  UniquePipeline wire_;
};

// The colour the attachments are cleared to (linear RGBA).
inline constexpr VkClearColorValue kBackground = {{0.015f, 0.017f, 0.022f, 1.0f}};

}  // namespace cubist::vk
