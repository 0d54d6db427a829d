// phi = (disc map of M's patch)^-1 o (disc map of P's patch), sampled at S_n's vertices.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "cubist/baker/disc_map.h"
#include "cubist/baker/polycube_map.h"
#include "cubist/baker/surface_query.h"
#include "cubist/engine/error.h"
#include "uv_locator.h"

namespace cubist {
namespace {

std::vector<glm::dvec3> localPositions(const TriangleMesh& surface, const Patch& patch) {
  std::vector<glm::dvec3> p;
  p.reserve(patch.vertexOrigin.size());
  for (uint32_t v : patch.vertexOrigin) p.push_back(surface.positions[v]);
  return p;
}

// Boundary arc length from each anchor to the next, as fractions of the perimeter.
std::vector<double> anchorSpanFractions(const std::vector<glm::dvec3>& p, const Patch& patch) {
  const std::size_t n = patch.boundary.size(), anchors = patch.anchorIndices.size();
  std::vector<double> spans(anchors, 0.0);
  double perimeter = 0.0;
  for (std::size_t j = 0; j < anchors; ++j) {
    const std::size_t begin = patch.anchorIndices[j], end = patch.anchorIndices[(j + 1) % anchors];
    std::size_t i = begin;
    do {
      const std::size_t next = (i + 1) % n;
      spans[j] += glm::length(p[patch.boundary[next]] - p[patch.boundary[i]]);
      i = next;
    } while (i != end);
    perimeter += spans[j];
  }
  for (double& s : spans) s /= perimeter;
  return spans;
}

// Where M's anchor 0 sits among P's anchors (the two lists are the same cycle, rotated).
std::size_t anchorShift(const Patch& onMesh, const Patch& onPolycube) {
  const std::size_t a = onMesh.anchorSamples.size();
  for (std::size_t shift = 0; shift < a; ++shift) {
    bool same = true;
    for (std::size_t j = 0; j < a && same; ++j)
      same = onPolycube.anchorSamples[(j + shift) % a] == onMesh.anchorSamples[j] &&
             onPolycube.boundaryCutEdges[(j + shift) % a] == onMesh.boundaryCutEdges[j];
    if (same) return shift;
  }
  CUBIST_ASSERT(false, "matched patches have the same boundary cycle");
  return 0;
}

struct PatchPairMap {
  std::vector<glm::dvec2> meshUv, polycubeUv;
};

// Both discs put the pair's samples at the same angles: each span between two samples gets
// the mean of its share of the perimeter on M and on P.
PatchPairMap mapPatchPair(const TriangleMesh& mesh, const TriangleMesh& polycube, const Patch& m, const Patch& p,
                          const DiscMapOptions& options) {
  const std::vector<glm::dvec3> pm = localPositions(mesh, m), pp = localPositions(polycube, p);
  const std::size_t anchors = m.anchorIndices.size(), shift = anchorShift(m, p);
  const std::vector<double> spanM = anchorSpanFractions(pm, m), spanP = anchorSpanFractions(pp, p);
  std::vector<DiscBoundaryAnchor> anchorsM, anchorsP;
  double angle = 0.0;
  for (std::size_t j = 0; j < anchors; ++j) {
    const std::size_t jp = (j + shift) % anchors;
    anchorsM.push_back({m.anchorIndices[j], angle});
    anchorsP.push_back({p.anchorIndices[jp], angle});
    angle += std::numbers::pi * (spanM[j] + spanP[jp]);
  }
  return {harmonicDiscMap(pm, m.triangles, m.boundary, circleBoundary(pm, m.boundary, anchorsM), options),
          harmonicDiscMap(pp, p.triangles, p.boundary, circleBoundary(pp, p.boundary, anchorsP), options)};
}

}  // namespace

MapSamples composePatchMaps(const Segmentation& segmentation, const SurfaceQuery& polycubeQuery,
                            const GridSurface& grid, PatchMapStats* stats, const DiscMapOptions& discs) {
  const TriangleMesh& mesh = *segmentation.mesh.surface;
  const TriangleMesh& polycube = *segmentation.polycube.surface;
  const std::size_t patchCount = segmentation.meshPatches.size();
  std::vector<PatchPairMap> maps(patchCount);
  std::size_t flippedOnMesh = 0, flippedOnPolycube = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : flippedOnMesh, flippedOnPolycube)
  for (std::size_t k = 0; k < patchCount; ++k) {
    const Patch& m = segmentation.meshPatches[k];
    const Patch& p = segmentation.polycubePatches[k];
    maps[k] = mapPatchPair(mesh, polycube, m, p, discs);
    flippedOnMesh += countFlippedTriangles(maps[k].meshUv, m.triangles);
    flippedOnPolycube += countFlippedTriangles(maps[k].polycubeUv, p.triangles);
  }
  if (stats) *stats = {patchCount, flippedOnMesh, flippedOnPolycube};

  std::vector<detail::UvLocator> locators;
  locators.reserve(patchCount);
  for (std::size_t k = 0; k < patchCount; ++k)
    locators.emplace_back(maps[k].meshUv, segmentation.meshPatches[k].triangles);
  // P's surface triangle -> (patch, triangle within the patch).
  std::vector<std::pair<uint32_t, uint32_t>> localOf(polycube.triangles.size());
  for (uint32_t k = 0; k < patchCount; ++k) {
    const Patch& p = segmentation.polycubePatches[k];
    for (uint32_t t = 0; t < p.triangleOrigin.size(); ++t) localOf[p.triangleOrigin[t]] = {k, t};
  }

  const std::size_t n = grid.domain.positions.size();
  MapSamples samples{std::vector<glm::dvec3>(n), std::vector<uint32_t>(n)};
  const double scale = boundingBox(polycube.positions).diagonal();
#pragma omp parallel
  {
    CoherentClosestPoint closestOnP(polycubeQuery, scale);
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < n; ++v) {
      const SurfacePoint onP = closestOnP(grid.domain.positions[v]);
      const auto [k, local] = localOf[onP.triangle];
      const auto& corners = segmentation.polycubePatches[k].triangles[local];
      const glm::dvec2 uv = onP.barycentric.x * maps[k].polycubeUv[corners[0]] +
                            onP.barycentric.y * maps[k].polycubeUv[corners[1]] +
                            onP.barycentric.z * maps[k].polycubeUv[corners[2]];
      const auto found = locators[k].locate(uv);
      const uint32_t t = segmentation.meshPatches[k].triangleOrigin[found.triangle];
      const auto& tri = mesh.triangles[t];
      samples.position[v] = found.barycentric.x * mesh.positions[tri[0]] +
                            found.barycentric.y * mesh.positions[tri[1]] +
                            found.barycentric.z * mesh.positions[tri[2]];
      samples.meshTriangle[v] = t;
    }
  }
  return samples;
}

}  // namespace cubist
