#pragma once
// The asset's base mesh turned into what the base passes draw (no Vulkan here).
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace cubist {
struct Asset;
}

namespace cubist::runtime {

struct SurfaceVertex {
  glm::vec3 position;
  glm::vec3 normal;  // the quad's (flat shading: a quad reads as one face)
  uint32_t patch;    // the polycube square it came from
  uint32_t irregular;  // corners of the quad whose valence is not 4
};

struct DrawMesh {
  // Two triangles per quad, (0,1,2) and (0,2,3), vertices not shared so every quad has
  // its own normal and patch id.
  std::vector<SurfaceVertex> triangles;
  // Line list: every quad edge once (shared edges are not repeated; diagonals never appear).
  std::vector<glm::vec3> edges;
  glm::vec3 center{0.0f};  // bounding sphere of the positions the quads use
  float radius = 0.0f;
};

// Throws InputError naming the quad when the base mesh is empty or inconsistent (a vertex
// index out of range, quadSquare of the wrong length, a non-finite position).
DrawMesh buildDrawMesh(const Asset& asset);

}  // namespace cubist::runtime
