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

// What the metrics need of one grid triangle: its singular values (before the area scale),
// its domain area, and whether its image faces against M there.
struct TriangleMeasure {
  glm::dvec2 singular{0.0};
  double domainArea = 0.0;
  bool againstM = false;
};

TriangleMeasure measureTriangle(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                uint32_t a, uint32_t b, uint32_t c) {
  const auto& P = grid.domain.positions;
  const auto& M = map.position;
  const glm::dvec3 imageNormal = glm::cross(M[b] - M[a], M[c] - M[a]);
  const glm::dvec3 surfaceNormal = faceNormal(mesh, map.meshTriangle[a]) + faceNormal(mesh, map.meshTriangle[b]) +
                                   faceNormal(mesh, map.meshTriangle[c]);
  TriangleMeasure m;
  m.singular = singularValues(P[a], P[b], P[c], M[a], M[b], M[c]);
  m.domainArea = triangleArea(P[a], P[b], P[c]);
  m.againstM = !(glm::dot(imageNormal, surfaceNormal) > 0.0);
  return m;
}

bool isFlipped(const TriangleMeasure& t, double scale) { return t.againstM || !(t.singular.y / scale > 1e-12); }

// Grid triangles in fixed blocks of quads (quad q's triangles are 2q and 2q + 1), the blocks
// in parallel: each block's sums run in triangle order and the blocks' sums in block order,
// so results do not depend on the thread count. each(block, triangle index, a, b, c).
constexpr std::size_t kQuadsPerBlock = 4096;

template <typename Each>
void forEachBlock(const GridSurface& grid, std::size_t blocks, Each each) {
  const auto& quads = grid.domain.quads;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t block = 0; block < blocks; ++block) {
    const std::size_t last = std::min(quads.size(), (block + 1) * kQuadsPerBlock);
    for (std::size_t q = block * kQuadsPerBlock; q < last; ++q) {
      each(block, 2 * q, quads[q][0], quads[q][1], quads[q][2]);
      each(block, 2 * q + 1, quads[q][0], quads[q][2], quads[q][3]);
    }
  }
}

std::size_t blockCount(const GridSurface& grid) {
  return (grid.domain.quads.size() + kQuadsPerBlock - 1) / kQuadsPerBlock;
}

}  // namespace

// The scale that makes the total areas of S_n and its image match.
double gridAreaScale(const GridSurface& grid, const MapSamples& map) {
  const auto& P = grid.domain.positions;
  const auto& M = map.position;
  const std::size_t blocks = blockCount(grid);
  std::vector<glm::dvec2> areas(blocks, glm::dvec2(0.0));  // domain, image
  forEachBlock(grid, blocks, [&](std::size_t block, std::size_t, uint32_t a, uint32_t b, uint32_t c) {
    areas[block] += glm::dvec2(triangleArea(P[a], P[b], P[c]), triangleArea(M[a], M[b], M[c]));
  });
  glm::dvec2 total(0.0);
  for (const glm::dvec2& area : areas) total += area;
  return std::sqrt(total.y / total.x);
}

GridTriangleQuality gridTriangleQuality(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                        uint32_t triangle, double scale) {
  const auto& q = grid.domain.quads[triangle / 2];
  const TriangleMeasure t = triangle % 2 == 0 ? measureTriangle(mesh, grid, map, q[0], q[1], q[2])
                                              : measureTriangle(mesh, grid, map, q[0], q[2], q[3]);
  if (isFlipped(t, scale)) return {true, 0.0};
  const glm::dvec2 s = t.singular / scale;
  return {false, 0.5 * (s.x / s.y + s.y / s.x)};
}

std::vector<uint32_t> flippedGridTriangles(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  const double scale = gridAreaScale(grid, map);
  const std::size_t blocks = blockCount(grid);
  std::vector<std::vector<uint32_t>> perBlock(blocks);
  forEachBlock(grid, blocks, [&](std::size_t block, std::size_t index, uint32_t a, uint32_t b, uint32_t c) {
    if (isFlipped(measureTriangle(mesh, grid, map, a, b, c), scale)) perBlock[block].push_back(uint32_t(index));
  });
  std::vector<uint32_t> flipped;
  for (const std::vector<uint32_t>& b : perBlock) flipped.insert(flipped.end(), b.begin(), b.end());
  return flipped;
}

MapMetrics distortionMetrics(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  const double scale = gridAreaScale(grid, map);
  struct Sums {
    std::size_t elements = 0, flipped = 0;
    double angle = 0.0, area = 0.0, weight = 0.0;
  };
  const std::size_t blocks = blockCount(grid);
  std::vector<Sums> perBlock(blocks);
  forEachBlock(grid, blocks, [&](std::size_t block, std::size_t, uint32_t a, uint32_t b, uint32_t c) {
    const TriangleMeasure t = measureTriangle(mesh, grid, map, a, b, c);
    Sums& sums = perBlock[block];
    ++sums.elements;
    if (isFlipped(t, scale)) {
      ++sums.flipped;
      return;  // a flipped element has no finite distortion; it is counted, not averaged
    }
    const glm::dvec2 s = t.singular / scale;
    sums.angle += t.domainArea * 0.5 * (s.x / s.y + s.y / s.x);
    sums.area += t.domainArea * 0.5 * (s.x * s.y + 1.0 / (s.x * s.y));
    sums.weight += t.domainArea;
  });
  MapMetrics metrics;
  double angleSum = 0.0, areaSum = 0.0, weightSum = 0.0;
  for (const Sums& sums : perBlock) {
    metrics.elements += sums.elements;
    metrics.flippedElements += sums.flipped;
    angleSum += sums.angle;
    areaSum += sums.area;
    weightSum += sums.weight;
  }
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
