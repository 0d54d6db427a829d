// Two-sided distances between M and a quad surface (surface_distance.h).
#include "cubist/baker/common/surface_distance.h"

#include <algorithm>

#include "cubist/baker/common/surface_query.h"

namespace cubist {

glm::dvec3 meshDistanceSample(const TriangleMesh& mesh, std::size_t i) {
  if (i < mesh.positions.size()) return mesh.positions[i];
  const auto& f = mesh.triangles[i - mesh.positions.size()];
  return (mesh.positions[f[0]] + mesh.positions[f[1]] + mesh.positions[f[2]]) / 3.0;
}

std::array<glm::dvec3, 4> quadDistanceSamples(const QuadMesh& surface, std::size_t q) {
  const auto& c = surface.quads[q];
  const auto& x = surface.positions;
  return {x[c[0]], 0.25 * (x[c[0]] + x[c[1]] + x[c[2]] + x[c[3]]), 0.5 * (x[c[0]] + x[c[1]]), 0.5 * (x[c[1]] + x[c[2]])};
}

SurfaceDistance measureSurfaceDistance(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                       const QuadMesh& dense) {
  const double diagonal = boundingBox(mesh.positions).diagonal();
  const SurfaceQuery denseQuery(dense, BvhQuality::quick);
  double toDense = 0.0;
  const std::size_t meshSamples = mesh.positions.size() + mesh.triangles.size();
#pragma omp parallel reduction(max : toDense)
  {
    CoherentClosestPoint closest(denseQuery, diagonal);
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < meshSamples; ++i) {
      const glm::dvec3 p = meshDistanceSample(mesh, i);
      // Only the largest distance is wanted: a point that cannot be farther than the largest
      // so far needs no search (on a fine grid, most of them).
      if (closest.distanceBound(p) > toDense) toDense = std::max(toDense, closest(p).distance);
    }
  }
  double toMesh = 0.0;
#pragma omp parallel reduction(max : toMesh)
  {
    CoherentClosestPoint closest(meshQuery, diagonal);
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < dense.quads.size(); ++q) {
      for (const glm::dvec3& p : quadDistanceSamples(dense, q))
        if (closest.distanceBound(p) > toMesh) toMesh = std::max(toMesh, closest(p).distance);
    }
  }
  SurfaceDistance d;
  d.meshToSurface = toDense / diagonal;
  d.surfaceToMesh = toMesh / diagonal;
  d.hausdorff = std::max(d.meshToSurface, d.surfaceToMesh);
  return d;
}

}  // namespace cubist
