#pragma once
// The ACC surface tessellated on the CPU at one uniform level, welded into an indexed mesh
// (no Vulkan here). cubist-view draws it instead of the tessellation pipelines when no patch
// on screen asks for more segments an edge than its level (TessOptions::uniformFarField):
// a tessellator has a cost per patch that dwarfs 2-32 triangles (lavapipe's is ~6-10 us a
// patch, docs/design/runtime.md), while the same triangles as a mesh cost almost nothing.
//
// Every shared vertex (a base vertex, a point on a base edge, an interior point) is evaluated
// once and shared by index, so the mesh is watertight by construction; a shared vertex's
// normal is the normalised sum of its faces' shading normals.
#include <cstdint>
#include <vector>

#include "draw_mesh.h"
#include "patch_mesh.h"

namespace cubist {
struct Asset;
}

namespace cubist::runtime {

struct UniformSurface {
  uint32_t level = 0;  // segments along every patch edge
  bool displaced = false;
  std::vector<SurfaceVertex> vertices;
  std::vector<uint32_t> indices;  // triangles, counter-clockwise seen from outside
};

// `displaced`: with the asset's displacement at scale 1, sampled at the level as the
// evaluation stage samples it at that density (displacedPosition, displacedNormal).
UniformSurface tessellateUniform(const Asset& asset, const PatchMesh& patches, uint32_t level, bool displaced);

// The uniform levels the view may draw instead of the tessellator (1, 2 and 4 segments an
// edge); the smallest that is at least `largestEdgeLevel`, or 0 when none is.
inline constexpr uint32_t kUniformFarFieldLevels[] = {1u, 2u, 4u};
uint32_t farFieldLevel(float largestEdgeLevel);

}  // namespace cubist::runtime
