// CPU evaluation of ACC patches: loads a face's control points the way the tessellation
// evaluation shader does and runs the shared formulas of patch_eval.h on them.
#include "cubist/engine/acc_patches.h"
#include "cubist/engine/error.h"
#include "cubist/engine/patch_eval.h"

namespace cubist {
namespace {

namespace pe = patch_eval;

// Control points of one face as the shader sees them: 20 slots, unused ones zero.
struct LoadedPatch {
  pe::uint kind = pe::kCubistPatchGregory;
  pe::uint edgeFlags = 0;
  pe::vec3 cp[kAccGregoryPointCount];
};

LoadedPatch loadPatch(const AccPatches& patches, uint32_t face) {
  CUBIST_ASSERT(face < patches.patches.size(), "ACC patch face index out of range");
  const AccPatch& patch = patches.patches[face];
  CUBIST_ASSERT(patch.firstFloat + 3 * patch.pointCount <= patches.controlPoints.size(),
                "ACC patch control points out of range");
  LoadedPatch loaded;
  loaded.kind = static_cast<pe::uint>(patch.kind);
  loaded.edgeFlags = patch.edgeFlags;
  const float* p = patches.controlPoints.data() + patch.firstFloat;
  for (uint32_t i = 0; i < kAccGregoryPointCount; ++i) {
    loaded.cp[i] = i < patch.pointCount ? pe::vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2])
                                        : pe::vec3(0.0f);
  }
  return loaded;
}

}  // namespace

AccSample evaluate(const AccPatches& patches, uint32_t face, float u, float v) {
  const LoadedPatch loaded = loadPatch(patches, face);
  AccSample sample;
  pe::cubistEvalPatch(loaded.kind, loaded.edgeFlags, loaded.cp, u, v, sample.position,
                      sample.normal, sample.du, sample.dv);
  return sample;
}

glm::vec3 evaluateEdge(const AccPatches& patches, uint32_t face, int edge, float s) {
  CUBIST_ASSERT(edge >= 0 && edge < 4, "ACC patch edge index out of range");
  const LoadedPatch loaded = loadPatch(patches, face);
  return pe::cubistEvalEdge(loaded.kind, loaded.edgeFlags, loaded.cp, edge, s);
}

}  // namespace cubist
