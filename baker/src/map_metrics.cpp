// The paper's quality measures of phi on S_n (section 5): angle and area distortion from the
// singular values of each grid triangle's map P -> M, flipped elements, Hausdorff distance.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "cubist/baker/dense_export.h"
#include "cubist/baker/polycube_map.h"
#include "cubist/baker/surface_query.h"

namespace cubist {
namespace {

// Singular values of the linear map taking triangle (a, b, c) onto (A, B, C).
glm::dvec2 singularValues(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                          const glm::dvec3& A, const glm::dvec3& B, const glm::dvec3& C) {
  // An orthonormal frame in the domain triangle's plane.
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 x = glm::normalize(e1);
  const glm::dvec3 y = glm::normalize(e2 - glm::dot(e2, x) * x);
  const double u1 = glm::dot(e1, x), u2 = glm::dot(e2, x), v2 = glm::dot(e2, y);
  // J maps (u, v) to 3D: J [u1 u2; 0 v2] = [E1 E2].
  const glm::dvec3 E1 = B - A, E2 = C - A;
  const glm::dvec3 ju = E1 / u1;
  const glm::dvec3 jv = (E2 - ju * u2) / v2;
  const double p = glm::dot(ju, ju), q = glm::dot(ju, jv), r = glm::dot(jv, jv);
  const double mean = 0.5 * (p + r), spread = std::sqrt(std::max(0.0, 0.25 * (p - r) * (p - r) + q * q));
  return {std::sqrt(mean + spread), std::sqrt(std::max(0.0, mean - spread))};
}

glm::dvec3 faceNormal(const TriangleMesh& mesh, uint32_t t) {
  const auto& f = mesh.triangles[t];
  return glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]], mesh.positions[f[2]] - mesh.positions[f[0]]);
}

template <typename Each>
void forEachGridTriangle(const GridSurface& grid, Each each) {
  for (const auto& q : grid.domain.quads) {
    each(q[0], q[1], q[2]);
    each(q[0], q[2], q[3]);
  }
}

// The image of grid triangle (a, b, c) faces against M there, or is degenerate.
bool isFlipped(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map, uint32_t a, uint32_t b,
               uint32_t c, double scale) {
  const auto& P = grid.domain.positions;
  const auto& M = map.position;
  const glm::dvec3 imageNormal = glm::cross(M[b] - M[a], M[c] - M[a]);
  const glm::dvec3 surfaceNormal = faceNormal(mesh, map.meshTriangle[a]) + faceNormal(mesh, map.meshTriangle[b]) +
                                   faceNormal(mesh, map.meshTriangle[c]);
  const glm::dvec2 s = singularValues(P[a], P[b], P[c], M[a], M[b], M[c]) / scale;
  return !(glm::dot(imageNormal, surfaceNormal) > 0.0) || !(s.y > 1e-12);
}

double areaScale(const GridSurface& grid, const MapSamples& map) {
  const auto& P = grid.domain.positions;
  const auto& M = map.position;
  double domainArea = 0.0, imageArea = 0.0;
  forEachGridTriangle(grid, [&](uint32_t a, uint32_t b, uint32_t c) {
    domainArea += triangleArea(P[a], P[b], P[c]);
    imageArea += triangleArea(M[a], M[b], M[c]);
  });
  return std::sqrt(imageArea / domainArea);  // so both total areas match
}

}  // namespace

std::vector<uint32_t> flippedGridTriangles(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  const double scale = areaScale(grid, map);
  std::vector<uint32_t> flipped;
  uint32_t index = 0;
  forEachGridTriangle(grid, [&](uint32_t a, uint32_t b, uint32_t c) {
    if (isFlipped(mesh, grid, map, a, b, c, scale)) flipped.push_back(index);
    ++index;
  });
  return flipped;
}

MapMetrics distortionMetrics(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  const auto& P = grid.domain.positions;
  const auto& M = map.position;
  const double scale = areaScale(grid, map);
  MapMetrics metrics;
  double angleSum = 0.0, areaSum = 0.0, weightSum = 0.0;
  forEachGridTriangle(grid, [&](uint32_t a, uint32_t b, uint32_t c) {
    ++metrics.elements;
    const glm::dvec2 s = singularValues(P[a], P[b], P[c], M[a], M[b], M[c]) / scale;
    const double weight = triangleArea(P[a], P[b], P[c]);
    if (isFlipped(mesh, grid, map, a, b, c, scale)) {
      ++metrics.flippedElements;
      return;  // a flipped element has no finite distortion; it is counted, not averaged
    }
    angleSum += weight * 0.5 * (s.x / s.y + s.y / s.x);
    areaSum += weight * 0.5 * (s.x * s.y + 1.0 / (s.x * s.y));
    weightSum += weight;
  });
  metrics.angleDistortion = weightSum > 0.0 ? angleSum / weightSum : 0.0;
  metrics.areaDistortion = weightSum > 0.0 ? areaSum / weightSum : 0.0;
  return metrics;
}

void measureHausdorff(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const GridSurface& grid,
                      const MapSamples& map, MapMetrics& metrics) {
  // The same two-sided sampling as the dense surface's distance, so the two can be compared.
  const SurfaceDistance d = measureSurfaceDistance(mesh, meshQuery, mappedGrid(grid, map));
  metrics.meshToGrid = d.meshToSurface;
  metrics.gridToMesh = d.surfaceToMesh;
  metrics.hausdorff = d.hausdorff;
}

}  // namespace cubist
