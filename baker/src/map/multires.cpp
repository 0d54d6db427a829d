// Carrying phi from S_k to S_{k+1}: each finer grid vertex starts at the bilinear blend of
// the coarse cell's images, projected onto M from the nearest coarse corner's triangle.
#include <algorithm>
#include <array>
#include <cmath>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/patch_maps.h"
#include "cubist/baker/map/multires.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/map/mesh_projector.h"

namespace cubist {
namespace {

// The coarse quad a finer grid vertex lies in, and where in it (s, t in [0, 1]).
struct CoarseCell {
  const std::array<uint32_t, 4>* quad;
  double s, t;
};

CoarseCell coarseCellOf(const GridSurface& coarse, const GridSurface& fine, std::size_t v) {
  const int r = coarse.resolution;
  const uint32_t face = fine.vertexBaseFace[v];
  const glm::dvec2 uv = fine.vertexUv[v] * double(r);
  const int i = std::clamp(int(std::floor(uv.x)), 0, r - 1), j = std::clamp(int(std::floor(uv.y)), 0, r - 1);
  // Coarse quads are stored face by face, row by row, corners (i,j),(i+1,j),(i+1,j+1),(i,j+1).
  return {&coarse.domain.quads[std::size_t(face) * std::size_t(r * r) + std::size_t(j * r + i)], uv.x - i, uv.y - j};
}

glm::dvec3 bilinear(const std::vector<glm::dvec3>& p, const CoarseCell& c) {
  const auto& q = *c.quad;
  const double s = c.s, t = c.t;
  return (1 - s) * (1 - t) * p[q[0]] + s * (1 - t) * p[q[1]] + s * t * p[q[2]] + (1 - s) * t * p[q[3]];
}

}  // namespace

MapSamples prolongateMap(const TriangleMesh& mesh, const GridSurface& coarse, const MapSamples& coarseMap,
                         const GridSurface& fine) {
  const detail::MeshProjector projector(mesh);
  const std::size_t n = fine.domain.positions.size();
  MapSamples result{std::vector<glm::dvec3>(n), std::vector<uint32_t>(n)};
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < n; ++v) {
    const CoarseCell cell = coarseCellOf(coarse, fine, v);
    const glm::dvec3 blend = bilinear(coarseMap.position, cell);
    const int nearest = cell.s < 0.5 ? (cell.t < 0.5 ? 0 : 3) : (cell.t < 0.5 ? 1 : 2);
    uint32_t triangle = coarseMap.meshTriangle[(*cell.quad)[std::size_t(nearest)]];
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
  std::vector<glm::dvec3> blends(fine.domain.positions.size());
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < blends.size(); ++v) blends[v] = bilinear(onP, coarseCellOf(coarse, fine, v));
  return carryToMesh(patches, polycubeQuery, blends);
}

}  // namespace cubist
