#pragma once
// The asset's ACC patches laid out for the patch pipelines (no Vulkan here), and the draw
// batching that works around lavapipe's limits.
//
// Layout: two patch lists, Regular faces (16 control points each) then Gregory faces (20),
// each list's control points unshared and sequential in one storage buffer of packed floats, and one
// PatchRecord per drawn patch (face, edge flags, kind, polycube square, irregular corners,
// and the asset's bounds for culling).
// The vertex stage pulls point gl_VertexIndex of its list and derives the record index as
// gl_VertexIndex / points-per-patch.
//
// Batching: lavapipe garbles a draw whose 1024-control-point chunk emits more than 65536
// evaluated vertices, and its cost grows with the square of the vertices one draw emits (the
// budget's default, 4096, is an empirical balance). So each list is drawn in consecutive
// ranges of patches whose estimated evaluated vertices (from the same edge levels the control
// stage computes, see patch_interface.h) stay within a budget; a single patch (at most
// 65^2 = 4225 vertices) always fits the hard limit.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "cubist/engine/acc_patches.h"
#include "cubist/runtime/view.h"
#include "cubist/shaders/patch_interface.h"

namespace cubist {
struct Asset;
}

namespace cubist::runtime {

struct PatchList {
  uint32_t firstRecord = 0;  // index of its first PatchRecord
  uint32_t firstPoint = 0;   // index of its first control point
  uint32_t count = 0;        // patches
  uint32_t pointsPerPatch = 0;
};

struct PatchMesh {
  AccPatches acc;  // buildAccPatches of the asset's base mesh, face order kept
  std::vector<glm::vec3> points;  // 3 floats each, packed (a float array in the shader)
  std::vector<gpu::PatchRecord> records;
  PatchList regular;
  PatchList gregory;
  std::vector<uint32_t> valenceHistogram;  // [valence] = vertices
  glm::vec3 center{0.0f};                  // bounding sphere of the control points
  float radius = 1.0f;
  float diagonal = 1.0f;  // of the base vertices' bounding box
  bool hasBounds = false;  // the asset has patch bounds (culling possible)
  // Per record, what the CPU's copy of the control stage reads every frame, gathered once:
  // the control points' box and each edge's four control points in canonical order.
  struct RecordGeometry {
    glm::vec3 lo{0.0f};
    glm::vec3 hi{0.0f};
    std::array<glm::vec3, 16> edges{};  // edge k: [4k, 4k + 4)
  };
  std::vector<RecordGeometry> geometry;
};

// Throws InputError (naming the face or vertex) when the base mesh is not a closed manifold
// quad mesh that ACC patches can be built for.
PatchMesh buildPatchMesh(const Asset& asset);

// The tessellator's segment count for a level (Vulkan's clamping and rounding rules).
uint32_t effectiveSegments(float level, TessSpacing spacing);

// Estimated vertices the evaluation stage runs for a quad patch with these outer levels
// (patch_eval edge order 0..3) and the inner levels the control stage derives from them.
uint32_t estimatedVertices(const std::array<float, 4>& edgeLevels, TessSpacing spacing);

// The control stage's four edge levels of record `record` (same formula, same canonical
// order), for the CPU's batching.
std::array<float, 4> edgeLevels(const PatchMesh& mesh, uint32_t record, const gpu::PatchConstants& constants);

// Whether the control stage culls record `record` under these constants (the same
// cubistPatchCulled on the same floats; the GPU may differ on a patch at a boundary).
bool patchCulled(const PatchMesh& mesh, uint32_t record, const gpu::PatchConstants& constants);

// Lavapipe garbles a draw whose 1024-control-point chunk emits more than 65536 evaluated
// vertices. A draw range is kept under this many vertices counting its culled patches as
// drawn, so that a patch the GPU keeps where the CPU culled it cannot push a draw over.
inline constexpr uint64_t kDrawVertexLimit = 60000;

struct DrawRange {
  uint32_t first = 0;  // patch index within its list
  uint32_t count = 0;
  uint32_t estimatedVertices = 0;
};

// Consecutive ranges covering all `vertexCounts.size()` patches, each as long as possible
// with its summed vertex counts within `budget` (and never empty), and, where the patches'
// counts without culling are given, those within kDrawVertexLimit.
std::vector<DrawRange> planDraws(std::span<const uint32_t> vertexCounts, uint32_t budget,
                                 std::span<const uint32_t> unculledCounts = {});

struct ListPlan {
  std::vector<DrawRange> ranges;
  uint32_t culled = 0;  // patches the CPU expects the control stage to cull
  float largestLevel = 0.0f;  // the largest edge level of the patches not culled
};

// planDraws for one list under the given constants (uniform or screen-space levels, culling
// when the constants ask for it).
ListPlan planListDraws(const PatchMesh& mesh, const PatchList& list, const gpu::PatchConstants& constants,
                       TessSpacing spacing, uint32_t budget);

}  // namespace cubist::runtime
