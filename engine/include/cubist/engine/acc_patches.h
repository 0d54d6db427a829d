#pragma once
// Approximate Catmull-Clark (ACC) patches of a closed all-quad base mesh S_0, shared by the
// baker (displacement texels are placed on this surface) and the runtime (which draws it).
//
//  - A face whose four corners have valence 4 is Regular: the exact Catmull-Clark limit,
//    the uniform bicubic B-spline of its 4x4 neighbourhood, stored in Bezier form.
//  - Any other face is a Gregory patch built as in ACC-2 (Loop, Schaefer, Ni, Castano,
//    "Approximating subdivision surfaces with Gregory patches for hardware tessellation",
//    2009): corners at the limit positions, edge points from the limit tangents, and two
//    interior points per corner from the twist construction.
//
// Construction is in double precision; the patches are stored in float, which is what the
// GPU evaluates. Control-point layouts, the (u,v) convention (corner 0 at (0,0), 1 at (1,0),
// 2 at (1,1), 3 at (0,1), as OpenSubdiv's quad faces) and the watertightness scheme are
// documented in patch_eval.h, whose functions evaluate() calls.
//
// Watertight by construction: the limit point of a vertex and the two edge points of an edge
// are converted to float once and copied into every face that uses them, for Regular and
// Gregory faces alike (for valence 4 the limit-tangent edge points are exactly the B-spline's
// Bezier edge points, so a Regular face beside a Gregory face shares its boundary curve).
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

enum class AccPatchKind : uint32_t { Regular = 0, Gregory = 1 };  // = kCubistPatch* in GLSL

inline constexpr uint32_t kAccRegularPointCount = 16;
inline constexpr uint32_t kAccGregoryPointCount = 20;

// One face's patch; four 32-bit words, so that an array of them is a std430 buffer.
struct AccPatch {
  AccPatchKind kind = AccPatchKind::Gregory;
  uint32_t firstFloat = 0;  // index into AccPatches::controlPoints of the first x
  uint32_t pointCount = 0;  // 16 (Regular) or 20 (Gregory), 3 floats each
  uint32_t edgeFlags = 0;   // bit k: edge k runs from the higher to the lower vertex id
                            // in increasing u (edges 0, 2) or v (edges 1, 3)
};

static_assert(sizeof(AccPatch) == 16, "AccPatch mirrors a 16-byte std430 struct");

struct AccPatches {
  std::vector<AccPatch> patches;     // one per quad, in the mesh's order
  std::vector<float> controlPoints;  // x,y,z per point, patches back to back
  std::vector<uint32_t> valences;    // per vertex; 0 for a vertex no quad uses
};

struct AccBuildOptions {
  // Build every face as a Gregory patch (a uniform patch type for the GPU; on valence-4
  // corners it reproduces the Regular patch up to rounding).
  bool gregoryEverywhere = false;
};

// A quad's edge flags (AccPatch::edgeFlags): bit k when edge k, read in increasing u (edges 0,
// 2: corners 0->1, 3->2) or v (edges 1, 3: corners 1->2, 0->3), goes from the higher to the
// lower vertex id. The patches, the tiles and the asset's checks all read edges by them.
uint32_t quadEdgeFlags(const std::array<uint32_t, 4>& q);

// Throws InputError when the mesh is not a closed, edge- and vertex-manifold quad mesh,
// a quad repeats a vertex or names one out of range, or a vertex has valence below 3.
AccPatches buildAccPatches(const QuadMesh& mesh, const AccBuildOptions& options = {});

struct AccSample {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};  // unit, du x dv (outward for CCW quads)
  glm::vec3 du{0.0f};
  glm::vec3 dv{0.0f};
};

// The patch of `face` at (u,v) in [0,1]^2, through patch_eval.h's cubistEvalPatch.
AccSample evaluate(const AccPatches& patches, uint32_t face, float u, float v);

// The position on edge `edge` (0..3, see patch_eval.h) of `face` at canonical parameter s,
// which runs from the edge's lower vertex id (s = 0) to its higher one (s = 1); the same
// floats from either face of the edge.
glm::vec3 evaluateEdge(const AccPatches& patches, uint32_t face, int edge, float s);

}  // namespace cubist
