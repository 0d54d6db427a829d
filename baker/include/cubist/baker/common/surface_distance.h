#pragma once
// Two-sided distances between M and a quad surface (S_n, or the dense reconstructed surface).
#include <array>
#include <cstddef>

#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

struct SurfaceDistance {
  double meshToSurface = 0.0;  // relative to M's bounding-box diagonal
  double surfaceToMesh = 0.0;
  double hausdorff = 0.0;      // the larger
};
// M -> surface at M's vertices and triangle centroids; surface -> M at the quads' vertices,
// centres and edge midpoints. Measures the dense surface here and S_n in map_metrics.
SurfaceDistance measureSurfaceDistance(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                       const QuadMesh& dense);
// Those samples: M's i-th (its vertices, then its triangles' centroids: positions + triangles
// of them), and quad q's four (its first corner, its centre and its first two edge midpoints).
glm::dvec3 meshDistanceSample(const TriangleMesh& mesh, std::size_t i);
std::array<glm::dvec3, 4> quadDistanceSamples(const QuadMesh& surface, std::size_t q);

}  // namespace cubist
