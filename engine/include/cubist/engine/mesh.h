#pragma once
// Plain CPU mesh types shared by the baker and the runtime.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace cubist {

// A triangle mesh with counter-clockwise triangles seen from outside.
struct TriangleMesh {
  std::vector<glm::dvec3> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
};

// A quad mesh with counter-clockwise quads seen from outside.
struct QuadMesh {
  std::vector<glm::dvec3> positions;
  std::vector<std::array<uint32_t, 4>> quads;
};

struct BoundingBox {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
  double diagonal() const;
};

BoundingBox boundingBox(const std::vector<glm::dvec3>& positions);

double triangleArea(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
inline double triangleArea(const TriangleMesh& mesh, const std::array<uint32_t, 3>& t) {
  return triangleArea(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
}

// Euler characteristic V - E + F of a closed surface and its genus (2 - chi) / 2.
// The counts are of the welded mesh; every edge must be shared by exactly two faces.
int eulerCharacteristic(std::size_t vertexCount, std::size_t edgeCount, std::size_t faceCount);
int genusFromEuler(int eulerCharacteristic, int componentCount = 1);

}  // namespace cubist
