// phi = (disc map of M's patch)^-1 o (disc map of P's patch), sampled at S_n's vertices.
#include <cmath>
#include <memory>
#include <numbers>

#include <glm/geometric.hpp>

#include "cubist/baker/map/disc_map.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/patch_maps.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/error.h"
#include "cubist/baker/common/uv_locator.h"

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

struct PatchParameterization::Data {
  const Segmentation& segmentation;
  std::vector<PatchPairMap> maps;
  std::vector<detail::UvLocator> meshLocators, polycubeLocators;
  // A surface triangle of M or of P -> (patch, triangle within the patch).
  std::vector<std::pair<uint32_t, uint32_t>> meshLocal, polycubeLocal;
  PatchMapStats stats;
};

PatchParameterization::PatchParameterization(const Segmentation& segmentation, const DiscMapOptions& discs)
    : data_(std::make_unique<Data>(Data{segmentation, {}, {}, {}, {}, {}, {}})) {
  const TriangleMesh& mesh = *segmentation.mesh.surface;
  const TriangleMesh& polycube = *segmentation.polycube.surface;
  const std::size_t patchCount = segmentation.meshPatches.size();
  Data& d = *data_;
  d.maps.resize(patchCount);
  std::size_t flippedOnMesh = 0, flippedOnPolycube = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : flippedOnMesh, flippedOnPolycube)
  for (std::size_t k = 0; k < patchCount; ++k) {
    const Patch& m = segmentation.meshPatches[k];
    const Patch& p = segmentation.polycubePatches[k];
    d.maps[k] = mapPatchPair(mesh, polycube, m, p, discs);
    flippedOnMesh += countFlippedTriangles(d.maps[k].meshUv, m.triangles);
    flippedOnPolycube += countFlippedTriangles(d.maps[k].polycubeUv, p.triangles);
  }
  d.stats = {patchCount, flippedOnMesh, flippedOnPolycube};
  // The locators keep references into maps, which is not resized from here on.
  d.meshLocators.reserve(patchCount);
  d.polycubeLocators.reserve(patchCount);
  for (std::size_t k = 0; k < patchCount; ++k) {
    d.meshLocators.emplace_back(d.maps[k].meshUv, segmentation.meshPatches[k].triangles);
    d.polycubeLocators.emplace_back(d.maps[k].polycubeUv, segmentation.polycubePatches[k].triangles);
  }
  d.meshLocal.resize(mesh.triangles.size());
  d.polycubeLocal.resize(polycube.triangles.size());
  for (uint32_t k = 0; k < patchCount; ++k) {
    const Patch& m = segmentation.meshPatches[k];
    for (uint32_t t = 0; t < m.triangleOrigin.size(); ++t) d.meshLocal[m.triangleOrigin[t]] = {k, t};
    const Patch& p = segmentation.polycubePatches[k];
    for (uint32_t t = 0; t < p.triangleOrigin.size(); ++t) d.polycubeLocal[p.triangleOrigin[t]] = {k, t};
  }
}

PatchParameterization::~PatchParameterization() = default;

const PatchMapStats& PatchParameterization::stats() const { return data_->stats; }

namespace {

// Through a patch pair's disc: from one side's triangle `local` at weights b to the other side.
SurfacePoint throughDisc(const Patch& from, const std::vector<glm::dvec2>& fromUv, const Patch& to,
                         const detail::UvLocator& toLocator, const TriangleMesh& toSurface, uint32_t local,
                         const glm::dvec3& b) {
  const auto& corners = from.triangles[local];
  const glm::dvec2 uv = b.x * fromUv[corners[0]] + b.y * fromUv[corners[1]] + b.z * fromUv[corners[2]];
  const auto found = toLocator.locate(uv);
  SurfacePoint onTo;
  onTo.triangle = to.triangleOrigin[found.triangle];
  onTo.barycentric = found.barycentric;
  const auto& t = toSurface.triangles[onTo.triangle];
  onTo.point = found.barycentric.x * toSurface.positions[t[0]] + found.barycentric.y * toSurface.positions[t[1]] +
               found.barycentric.z * toSurface.positions[t[2]];
  return onTo;
}

}  // namespace

SurfacePoint PatchParameterization::toMesh(uint32_t polycubeTriangle, const glm::dvec3& barycentric) const {
  const Data& d = *data_;
  const auto [k, local] = d.polycubeLocal[polycubeTriangle];
  return throughDisc(d.segmentation.polycubePatches[k], d.maps[k].polycubeUv, d.segmentation.meshPatches[k],
                     d.meshLocators[k], *d.segmentation.mesh.surface, local, barycentric);
}

SurfacePoint PatchParameterization::toPolycube(uint32_t meshTriangle, const glm::dvec3& barycentric) const {
  const Data& d = *data_;
  const auto [k, local] = d.meshLocal[meshTriangle];
  return throughDisc(d.segmentation.meshPatches[k], d.maps[k].meshUv, d.segmentation.polycubePatches[k],
                     d.polycubeLocators[k], *d.segmentation.polycube.surface, local, barycentric);
}

MapSamples carryToMesh(const PatchParameterization& patches, const SurfaceQuery& polycubeQuery,
                       const std::vector<glm::dvec3>& points) {
  const std::size_t n = points.size();
  MapSamples samples{std::vector<glm::dvec3>(n), std::vector<uint32_t>(n)};
  const double scale = boundingBox(polycubeQuery.mesh().positions).diagonal();
#pragma omp parallel
  {
    CoherentClosestPoint closestOnP(polycubeQuery, scale);
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < n; ++v) {
      const SurfacePoint onP = closestOnP(points[v]);
      const SurfacePoint onM = patches.toMesh(onP.triangle, onP.barycentric);
      samples.position[v] = onM.point;
      samples.meshTriangle[v] = onM.triangle;
    }
  }
  return samples;
}

MapSamples composePatchMaps(const PatchParameterization& patches, const SurfaceQuery& polycubeQuery,
                            const GridSurface& grid) {
  return carryToMesh(patches, polycubeQuery, grid.domain.positions);
}

}  // namespace cubist
