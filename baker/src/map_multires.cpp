// Carrying phi from S_k to S_{k+1}: each finer grid vertex starts at the bilinear blend of
// the coarse cell's images, projected onto M from the nearest coarse corner's triangle.
#include <algorithm>
#include <cmath>

#include "cubist/baker/polycube_map.h"
#include "mesh_projector.h"

namespace cubist {

MapSamples prolongateMap(const TriangleMesh& mesh, const GridSurface& coarse, const MapSamples& coarseMap,
                         const GridSurface& fine) {
  const detail::MeshProjector projector(mesh);
  const int r = coarse.resolution;
  const std::size_t n = fine.domain.positions.size();
  MapSamples result{std::vector<glm::dvec3>(n), std::vector<uint32_t>(n)};
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v) {
    const uint32_t face = fine.vertexBaseFace[v];
    const glm::dvec2 uv = fine.vertexUv[v] * double(r);
    const int i = std::clamp(int(std::floor(uv.x)), 0, r - 1), j = std::clamp(int(std::floor(uv.y)), 0, r - 1);
    const double s = uv.x - i, t = uv.y - j;
    // Coarse quads are stored face by face, row by row, corners (i,j),(i+1,j),(i+1,j+1),(i,j+1).
    const auto& quad = coarse.domain.quads[std::size_t(face) * std::size_t(r * r) + std::size_t(j * r + i)];
    const glm::dvec3 blend = (1 - s) * (1 - t) * coarseMap.position[quad[0]] + s * (1 - t) * coarseMap.position[quad[1]] +
                             s * t * coarseMap.position[quad[2]] + (1 - s) * t * coarseMap.position[quad[3]];
    const int nearest = s < 0.5 ? (t < 0.5 ? 0 : 3) : (t < 0.5 ? 1 : 2);
    uint32_t triangle = coarseMap.meshTriangle[quad[std::size_t(nearest)]];
    result.position[v] = projector.project(blend, triangle);
    result.meshTriangle[v] = triangle;
  }
  return result;
}

MapSamples prolongateThroughPatches(const PatchParameterization& patches, const SurfaceQuery& polycubeQuery,
                                    const TriangleMesh& mesh, const GridSurface& coarse, const MapSamples& coarseMap,
                                    const GridSurface& fine) {
  std::vector<glm::dvec3> onP(coarseMap.position.size());
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < onP.size(); ++v) {
    const auto& t = mesh.triangles[coarseMap.meshTriangle[v]];
    const glm::dvec3 b = closestPointBarycentric(coarseMap.position[v], mesh.positions[t[0]], mesh.positions[t[1]],
                                                 mesh.positions[t[2]]);
    onP[v] = patches.toPolycube(coarseMap.meshTriangle[v], b).point;
  }
  const int r = coarse.resolution;
  const std::size_t n = fine.domain.positions.size();
  MapSamples result{std::vector<glm::dvec3>(n), std::vector<uint32_t>(n)};
  const double scale = boundingBox(polycubeQuery.mesh().positions).diagonal();
#pragma omp parallel
  {
    CoherentClosestPoint closestOnP(polycubeQuery, scale);
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < n; ++v) {
      const uint32_t face = fine.vertexBaseFace[v];
      const glm::dvec2 uv = fine.vertexUv[v] * double(r);
      const int i = std::clamp(int(std::floor(uv.x)), 0, r - 1), j = std::clamp(int(std::floor(uv.y)), 0, r - 1);
      const double s = uv.x - i, t = uv.y - j;
      const auto& quad = coarse.domain.quads[std::size_t(face) * std::size_t(r * r) + std::size_t(j * r + i)];
      const glm::dvec3 blend = (1 - s) * (1 - t) * onP[quad[0]] + s * (1 - t) * onP[quad[1]] + s * t * onP[quad[2]] +
                               (1 - s) * t * onP[quad[3]];
      const SurfacePoint p = closestOnP(blend);
      const SurfacePoint m = patches.toMesh(p.triangle, p.barycentric);
      result.position[v] = m.point;
      result.meshTriangle[v] = m.triangle;
    }
  }
  return result;
}

}  // namespace cubist
