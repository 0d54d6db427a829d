#pragma once
// For tests: run the patch pipelines once with the capture evaluation stage and hand back
// every vertex it evaluated (face, tessellation coordinate, canonical edge parameter and
// position), so the CPU can compare them with engine's evaluate() and across shared edges.
#include <cstdint>
#include <vector>

#include "cubist/runtime/view.h"
#include "cubist/shaders/patch_interface.h"
#include "patch_mesh.h"
#include "patch_renderer.h"

namespace cubist::runtime {

struct TessCapture {
  std::vector<gpu::CapturedVertex> vertices;  // in invocation order; may repeat a (face, u, v)
  uint32_t written = 0;                       // appends attempted (more than held: capacity too small)
  vk::PatchDrawStats stats;
};

// Uses options' camera, size and tessellation (not its colour or wireframe).
TessCapture captureTessellation(const Asset& asset, const PatchMesh& patches, const RenderOptions& options,
                                const GpuOptions& gpu, uint32_t capacity);

}  // namespace cubist::runtime
