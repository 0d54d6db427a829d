#pragma once
// The ACC patch pipelines: Regular and Gregory patch lists, each drawn in batches (see
// patch_mesh.h), filled and optionally as a wireframe of the tessellated triangles. Owns the
// control-point and record buffers, the descriptor set and the pipelines.
#include <map>
#include <optional>
#include <vector>

#include "displacement_textures.h"
#include "patch_mesh.h"
#include "pipeline.h"
#include "resources.h"

namespace cubist::vk {

enum class PatchVariant {
  Acc,       // the ACC surface (patch_eval.h)
  Bilinear,  // the same patches, bilinear through their corners (benchmark baseline; equal spacing)
  Capture,   // Acc, rasterizer off, every evaluated vertex appended to a host-visible buffer
};

struct PatchDrawStats {
  uint32_t drawCalls = 0;
  uint32_t maxVerticesPerDraw = 0;  // estimated
  uint64_t estimatedVertices = 0;
  uint32_t patches = 0;        // in the lists (per pass)
  uint32_t patchesCulled = 0;  // of them, culled as the CPU repeats the control stage's test
  uint32_t farFieldLevel = 0;  // the uniform surface's level when it was drawn instead (0: not)
};

class PatchRenderer {
public:
  // `displacement`: the asset's (uploaded here; may be absent). `captureCapacity`: vertices
  // the capture buffer holds (Capture only).
  PatchRenderer(const Device& device, const runtime::PatchMesh& mesh,
                const std::optional<AssetDisplacement>& displacement, VkRenderPass pass,
                runtime::TessSpacing spacing, PatchVariant variant, uint32_t captureCapacity = 0,
                const std::vector<const AssetMorphTarget*>& morphs = {}, const AssetHeatMaps* heat = nullptr,
                const AssetPaint* paint = nullptr);

  // A frame's draws, planned on the CPU from `constants` (the camera, tessellation and
  // colour): the flags they draw with (the displacement flag dropped where there is none to
  // draw, culling where there are no bounds for what is drawn), each list's draw ranges, the
  // patches the control stage will cull and the largest edge level of the rest.
  struct FramePlan {
    gpu::PatchConstants constants{};
    std::vector<runtime::DrawRange> ranges[2];  // Regular, Gregory
    uint32_t patches = 0;
    uint32_t culled = 0;
    float largestLevel = 0.0f;
  };
  FramePlan plan(const gpu::PatchConstants& constants, uint32_t vertexBudget) const;

  // Records the planned draws inside a render pass whose viewport and scissor are set; the
  // list fields of the constants are filled in here.
  PatchDrawStats record(VkCommandBuffer cmd, const FramePlan& plan, bool wireframe) const;
  PatchDrawStats record(VkCommandBuffer cmd, const gpu::PatchConstants& constants, bool wireframe,
                        uint32_t vertexBudget) const {
    return record(cmd, plan(constants, vertexBudget), wireframe);
  }


  // Capture: zeroes the counter (call before submitting), and reads what the last frame
  // wrote (after its fence). `written` is how many vertices the shader tried to append.
  void resetCapture() const;
  std::vector<gpu::CapturedVertex> readCapture(uint32_t& written) const;
  // Capture: makes the evaluation stage's writes visible to the host; after the render pass.
  void recordCaptureBarrier(VkCommandBuffer cmd) const;

  // Bytes of device memory this renderer's buffers and textures take (control points,
  // records, tile words and texel buffer, capture).
  VkDeviceSize deviceBytes() const;
  bool hasDisplacement() const { return textures_.present; }

  // Replaces the paint the fragment stage reads (the editor's Paint mode after a stroke): the
  // texel buffer is uploaded again and the descriptor set rewritten. No command buffer that
  // uses this renderer may be pending (wait for the frame's fence first).
  void setPaint(const AssetPaint* paint);

private:
  const Device* device_;
  const runtime::PatchMesh* mesh_;
  // What the texel buffer was made from (the asset outlives the renderer), for setPaint.
  const std::optional<AssetDisplacement>* displacement_ = nullptr;
  std::vector<const AssetMorphTarget*> morphs_;
  const AssetHeatMaps* heat_ = nullptr;
  runtime::TessSpacing spacing_;
  PatchVariant variant_;
  Buffer points_;
  Buffer records_;
  Buffer capture_;
  uint32_t captureCapacity_ = 0;
  DisplacementTextures textures_;
  UniqueDescriptorSetLayout setLayout_;
  UniqueDescriptorPool pool_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;  // freed with the pool
  UniquePipelineLayout layout_;
  VkRenderPass pass_ = VK_NULL_HANDLE;
  bool lineMode_ = false;  // the wireframe pass is available
  // Built on first use, one per list (Regular, Gregory), pass (fill, line), colour mode and
  // displacement on/off (specialization constants; see patch_interface.h).
  VkPipeline pipeline(int list, bool line, uint32_t colorMode, bool displaced) const;
  uint32_t drawFlags(const gpu::PatchConstants& constants) const;
  mutable std::map<uint32_t, UniquePipeline> pipelines_;
};

}  // namespace cubist::vk
