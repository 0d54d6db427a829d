#pragma once
// Test inputs and the exact Catmull-Clark limit surface (OpenSubdiv) that ACC patches are
// measured against.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist::acc_test {

QuadMesh cubeMesh();                            // 8 valence-3 corners, 6 quads
QuadMesh subdivide(const QuadMesh& mesh, int levels);  // uniform Catmull-Clark (OpenSubdiv)
QuadMesh torusMesh(int rings, int segments);    // all valence 4, tube radius wobbles
// A polycube of four cells, one at the origin and one along each axis (valences 3, 4, 5
// and 6), each surface square split split x split.
QuadMesh tripodMesh(int split);
// The surface of content/bunny-small.polycube.json: a real base mesh, valences 3 to 6.
QuadMesh bunnyPolycubeMesh();

double bboxDiagonal(const QuadMesh& mesh);

// The angle between two directions, accurate near 0 (unlike acos of a float dot product).
double angleBetween(const glm::dvec3& a, const glm::dvec3& b);

// For every quad and edge k (corner k -> k+1): the neighbouring quad and its edge index.
struct EdgeNeighbour {
  uint32_t face;
  int edge;
};
std::vector<std::array<EdgeNeighbour, 4>> edgeNeighbours(const QuadMesh& mesh);

// The point of edge `edge` of a quad at the patch parameter w along it (u for edges 0, 2,
// v for 1, 3), as (u, v).
glm::vec2 edgeParameter(int edge, float w);

// The exact limit surface: feature-adaptive refinement with Gregory end caps at a deep
// isolation level, evaluated in double. With isolationLevel 0 it is instead OpenSubdiv's own
// base-level approximation: B-splines on regular faces, and on the others its Gregory-basis
// end caps, which follow the same ACC-2 construction.
class LimitSurface {
public:
  struct Sample {
    glm::dvec3 position;
    glm::dvec3 du;
    glm::dvec3 dv;
  };
  explicit LimitSurface(const QuadMesh& mesh, int isolationLevel = 8);
  ~LimitSurface();
  LimitSurface(const LimitSurface&) = delete;
  LimitSurface& operator=(const LimitSurface&) = delete;
  Sample evaluate(uint32_t face, double u, double v) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cubist::acc_test
