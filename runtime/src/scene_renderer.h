#pragma once
// Draws the asset into a render pass: the tessellated ACC surface (PatchRenderer), or the
// flat base mesh (the shaded or patch-coloured quads, optionally their edges). Owns the base
// vertex buffers and pipelines, and the patch renderer when the device can tessellate.
#include <map>
#include <optional>

#include "cubist/runtime/view.h"
#include "cubist/shaders/draw_interface.h"
#include "draw_mesh.h"
#include "patch_renderer.h"
#include "pipeline_statistics.h"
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
  bool base = false;
  runtime::TessOptions tess;
  bool displacement = true;
  float displacementScale = 1.0f;
  glm::vec4 morphWeights{0.0f};  // of the morph targets the renderer was built with
  VkOffset2D origin{0, 0};  // of the viewport in the framebuffer (the editor's side-by-side panes)
  // The base mesh's patch words are colours (CUBIST_COLOR_PACKED), whatever `color` says.
  bool packedColors = false;
};

class SceneRenderer {
public:
  // `pass` must stay alive while the renderer does; pipelines are built for it. Without
  // `patches` only the base mesh can be drawn.
  // `asset` (which `patches` was built from) must outlive the renderer: the uniform surfaces
  // are tessellated from it on first use. `heatMaps`: upload the asset's heat maps (if it has
  // them) for the heat colourings.
  SceneRenderer(const Device& device, const Asset& asset, const runtime::DrawMesh& mesh,
                const runtime::PatchMesh* patches, VkRenderPass pass, runtime::TessSpacing spacing,
                const std::vector<const AssetMorphTarget*>& morphs = {}, bool heatMaps = false);

  // Records into `cmd`, inside a render pass begun on a framebuffer of `view.extent`.
  PatchDrawStats record(VkCommandBuffer cmd, const FrameView& view) const;

  const runtime::DrawMesh& mesh() const { return mesh_; }
  // The base mesh drawn from now on (the editor recolours its surfaces after each
  // segmentation). The device must no longer read the old buffers: wait for it first.
  void replaceBaseMesh(const runtime::DrawMesh& mesh);
  // New patch words for the base mesh's triangles (one a triangle), its positions kept: only the
  // triangles' vertex buffer is uploaded again. The device must no longer read it: wait first.
  void recolorBaseMesh(const std::vector<uint32_t>& trianglePatch);
  bool hasPatches() const { return patches_.has_value(); }
  bool hasDisplacement() const { return patches_ && patches_->hasDisplacement(); }
  // Of the ACC surface's buffers, or with no patches of the base mesh's.
  VkDeviceSize deviceBytes() const;
  // Of the base mesh's vertex buffers (its triangles and edges), what a --base frame draws from.
  VkDeviceSize baseDeviceBytes() const { return surfaceVertices_.allocated + edgeVertices_.allocated; }
  const runtime::PatchMesh* patchMesh() const { return patchMesh_; }
  // The paint --color paint draws, replaced (PatchRenderer::setPaint; no frame in flight).
  void setPaint(const AssetPaint* paint) {
    if (patches_) patches_->setPaint(paint);
  }

private:
  runtime::DrawMesh mesh_;
  Buffer surfaceVertices_;
  Buffer edgeVertices_;
  UniquePipelineLayout layout_;
  VkDevice device_ = VK_NULL_HANDLE;
  VkRenderPass pass_ = VK_NULL_HANDLE;
  // The base surface pass per colour mode (a specialization constant), built on first use.
  mutable std::map<uint32_t, UniquePipeline> surfaces_;
  UniquePipeline wire_;
  const runtime::PatchMesh* patchMesh_ = nullptr;
  std::optional<PatchRenderer> patches_;
  const Device* gpu_ = nullptr;
  const Asset* asset_ = nullptr;
  // Uniform surfaces by level and displacement (level * 2 + displaced), built on first use.
  struct UniformDraw {
    Buffer vertices;
    Buffer indices;
    uint32_t indexCount = 0;
    VkIndexType indexType = VK_INDEX_TYPE_UINT32;
  };
  mutable std::map<uint32_t, UniformDraw> uniform_;
  const UniformDraw& uniformSurface(uint32_t level, bool displaced) const;
};

// A frame's statistics from what record() returned and the device's counts, if any. `base`:
// the frame drew the base mesh (the window's B key), so no patches and the base mesh's bytes.
runtime::FrameStats frameStats(const SceneRenderer& renderer, const PatchDrawStats& drawn,
                               const std::optional<DrawnCounts>& counts, bool base = false);

// The camera, light, tessellation and colour of a frame as the patch pipelines take them
// (the list fields are left for PatchRenderer::record).
gpu::PatchConstants patchConstants(const runtime::DrawMesh& framing, const FrameView& view);

// The base surface pass (base.vert/base.frag: SurfaceVertex triangles, DrawConstants push
// constants), also used by the benchmark's pre-tessellated mesh, and its pipeline layout.
PipelineDesc baseSurfaceDesc(uint32_t colorMode);
UniquePipelineLayout createBaseLayout(VkDevice device);
gpu::DrawConstants baseConstants(const runtime::DrawMesh& framing, const FrameView& view);

// The colour the attachments are cleared to (linear RGBA).
inline constexpr VkClearColorValue kBackground = {{0.015f, 0.017f, 0.022f, 1.0f}};

}  // namespace cubist::vk
