#pragma once
// Two-sided distances between M and a surface: a quad surface (S_n, or the dense reconstructed
// surface) or a triangle mesh (M simplified, the reference a game would ship instead).
#include <array>
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

// What a measure finds: the largest distances always; the RMS only when asked for, since it
// needs every sample's distance where the largest alone skips most searches.
enum class DistanceStatistics { largest, largestAndRms };

struct SurfaceDistance {
  double meshToSurface = 0.0;  // relative to M's bounding-box diagonal
  double surfaceToMesh = 0.0;
  double hausdorff = 0.0;      // the larger
  // With DistanceStatistics::largestAndRms: the root mean square of every sample's distance,
  // both directions' samples pooled, relative to the diagonal; 0 without.
  double rms = 0.0;
};
// M -> surface at M's vertices and triangle centroids; surface -> M at the quads' vertices,
// centres and edge midpoints. Measures the dense surface here and S_n in map_metrics.
SurfaceDistance measureSurfaceDistance(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const QuadMesh& dense,
                                       DistanceStatistics statistics = DistanceStatistics::largest);
// The same for a triangle surface: M -> surface at M's vertices and triangle centroids;
// surface -> M at triangleDistanceSamples(surface).
SurfaceDistance measureSurfaceDistance(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                       const TriangleMesh& surface,
                                       DistanceStatistics statistics = DistanceStatistics::largest);
// Those samples: M's i-th (its vertices, then its triangles' centroids: positions + triangles
// of them), and quad q's four (its first corner, its centre and its first two edge midpoints).
glm::dvec3 meshDistanceSample(const TriangleMesh& mesh, std::size_t i);
std::array<glm::dvec3, 4> quadDistanceSamples(const QuadMesh& surface, std::size_t q);
// A triangle surface's, each point once: every vertex (so pass a mesh without unused ones),
// every triangle's centroid, and the midpoint of every edge, however many triangles share it.
std::vector<glm::dvec3> triangleDistanceSamples(const TriangleMesh& surface);

}  // namespace cubist
