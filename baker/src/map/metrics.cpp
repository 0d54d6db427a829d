// The paper's quality measures of phi on S_n (section 5): angle and area distortion from the
// singular values of each grid triangle's map P -> M, flipped elements, Hausdorff distance.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/common/surface_query.h"

namespace cubist {
namespace {

// What the metrics need of one grid triangle's linear map P -> M: with J its Jacobian and
// sigma1 >= sigma2 its singular values, from the two triangles' Gram matrices G (domain) and
// H (image), J^T J ~ G^-1 H, so sigma1^2 + sigma2^2 = tr(G^-1 H) and (sigma1 sigma2)^2 =
// det H / det G: no frames, and one square root for each quantity.
struct TriangleMeasure {
  double angle = 0.0;         // (sigma1 / sigma2 + sigma2 / sigma1) / 2, which no scale changes
  double sigmaProduct = 0.0;  // sigma1 sigma2, before the area scale
  double sigmaMinSquared = 0.0;
  double domainArea = 0.0;
  bool againstM = false;      // its image faces against M there
};

// normalOf(t): M's triangle t's normal, unnormalised (only the three corners' sum is used).
template <typename NormalOf>
TriangleMeasure measureTriangle(const NormalOf& normalOf, const GridSurface& grid, const MapSamples& map, uint32_t a,
                                uint32_t b, uint32_t c) {
  const auto& P = grid.domain.positions;
  const auto& M = map.position;
  const glm::dvec3 e1 = P[b] - P[a], e2 = P[c] - P[a], E1 = M[b] - M[a], E2 = M[c] - M[a];
  const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
  const double h11 = glm::dot(E1, E1), h12 = glm::dot(E1, E2), h22 = glm::dot(E2, E2);
  const double domainDet = g11 * g22 - g12 * g12;
  const glm::dvec3 surfaceNormal =
      normalOf(map.meshTriangle[a]) + normalOf(map.meshTriangle[b]) + normalOf(map.meshTriangle[c]);
  TriangleMeasure m;
  m.againstM = !(glm::dot(glm::cross(E1, E2), surfaceNormal) > 0.0);
  if (!(domainDet > 0.0)) {
    m.againstM = true;  // a degenerate domain triangle has no map to measure
    return m;
  }
  const double sumOfSquares = (g22 * h11 - 2.0 * g12 * h12 + g11 * h22) / domainDet;
  const double productSquared = std::max(0.0, h11 * h22 - h12 * h12) / domainDet;
  const double half = 0.5 * sumOfSquares;
  const double maxSquared = half + std::sqrt(std::max(0.0, half * half - productSquared));
  m.sigmaProduct = std::sqrt(productSquared);
  m.sigmaMinSquared = maxSquared > 0.0 ? productSquared / maxSquared : 0.0;
  m.angle = 0.5 * sumOfSquares / m.sigmaProduct;
  m.domainArea = 0.5 * std::sqrt(domainDet);
  return m;
}

bool isFlipped(const TriangleMeasure& t, double scale) {
  return t.againstM || !(t.sigmaMinSquared > 1e-24 * scale * scale);
}

glm::dvec3 faceNormal(const TriangleMesh& mesh, uint32_t t) {
  const auto& f = mesh.triangles[t];
  return glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]], mesh.positions[f[2]] - mesh.positions[f[0]]);
}

// All of M's triangle normals, for the passes over the whole grid.
struct FaceNormals {
  explicit FaceNormals(const TriangleMesh& mesh) : normals(mesh.triangles.size()) {
    for (uint32_t t = 0; t < normals.size(); ++t) normals[t] = faceNormal(mesh, t);
  }
  const glm::dvec3& operator()(uint32_t t) const { return normals[t]; }
  std::vector<glm::dvec3> normals;
};

// Grid triangles in fixed blocks of quads (quad q's triangles are 2q and 2q + 1), the blocks
// in parallel: each block's sums run in triangle order and the blocks' sums in block order,
// so results do not depend on the thread count. each(block, triangle index, a, b, c).
constexpr std::size_t kQuadsPerBlock = 4096;
// Each block's sums sit on their own cache line: two threads adding into neighbouring blocks'
// sums on one line would make every triangle a cache miss.
constexpr std::size_t kCacheLine = 64;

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
  struct alignas(kCacheLine) Areas {
    glm::dvec2 sum{0.0};  // domain, image
  };
  std::vector<Areas> areas(blocks);
  forEachBlock(grid, blocks, [&](std::size_t block, std::size_t, uint32_t a, uint32_t b, uint32_t c) {
    areas[block].sum += glm::dvec2(triangleArea(P[a], P[b], P[c]), triangleArea(M[a], M[b], M[c]));
  });
  glm::dvec2 total(0.0);
  for (const Areas& area : areas) total += area.sum;
  return std::sqrt(total.y / total.x);
}

GridTriangleQuality gridTriangleQuality(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                        uint32_t triangle, double scale) {
  const auto& q = grid.domain.quads[triangle / 2];
  const auto normalOf = [&](uint32_t t) { return faceNormal(mesh, t); };
  const TriangleMeasure t = triangle % 2 == 0 ? measureTriangle(normalOf, grid, map, q[0], q[1], q[2])
                                              : measureTriangle(normalOf, grid, map, q[0], q[2], q[3]);
  if (isFlipped(t, scale)) return {true, 0.0};
  return {false, t.angle};
}

std::vector<uint32_t> flippedGridTriangles(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  const double scale = gridAreaScale(grid, map);
  const FaceNormals normals(mesh);
  const std::size_t blocks = blockCount(grid);
  std::vector<std::vector<uint32_t>> perBlock(blocks);
  forEachBlock(grid, blocks, [&](std::size_t block, std::size_t index, uint32_t a, uint32_t b, uint32_t c) {
    if (isFlipped(measureTriangle(normals, grid, map, a, b, c), scale)) perBlock[block].push_back(uint32_t(index));
  });
  std::vector<uint32_t> flipped;
  for (const std::vector<uint32_t>& b : perBlock) flipped.insert(flipped.end(), b.begin(), b.end());
  return flipped;
}

std::vector<GridQuadDistortion> gridQuadDistortion(const TriangleMesh& mesh, const GridSurface& grid,
                                                   const MapSamples& map, float foldedAngle) {
  const double scale = gridAreaScale(grid, map);
  const FaceNormals normals(mesh);
  const auto& quads = grid.domain.quads;
  std::vector<GridQuadDistortion> out(quads.size());
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < quads.size(); ++q) {
    const auto& c = quads[q];
    const std::array<std::array<uint32_t, 3>, 4> triangles = {
        {{c[0], c[1], c[2]}, {c[0], c[2], c[3]}, {c[0], c[1], c[3]}, {c[1], c[2], c[3]}}};
    double angle = 0.0, logArea = 0.0;
    int measured = 0;
    GridQuadDistortion& d = out[q];
    for (const auto& t : triangles) {
      const TriangleMeasure m = measureTriangle(normals, grid, map, t[0], t[1], t[2]);
      if (isFlipped(m, scale)) {
        ++d.folded;
        angle += double(foldedAngle);
        continue;
      }
      angle += std::min(m.angle, double(foldedAngle));
      logArea += std::log2(m.sigmaProduct / (scale * scale));
      ++measured;
    }
    d.angle = float(angle / 4.0);
    d.logArea = measured > 0 ? float(logArea / measured) : 0.0f;
  }
  return out;
}

MapMetrics distortionMetrics(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map) {
  const double scale = gridAreaScale(grid, map);
  const FaceNormals normals(mesh);
  struct alignas(kCacheLine) Sums {
    std::size_t elements = 0, flipped = 0;
    double angle = 0.0, area = 0.0, weight = 0.0;
  };
  const std::size_t blocks = blockCount(grid);
  std::vector<Sums> perBlock(blocks);
  forEachBlock(grid, blocks, [&](std::size_t block, std::size_t, uint32_t a, uint32_t b, uint32_t c) {
    const TriangleMeasure t = measureTriangle(normals, grid, map, a, b, c);
    Sums& sums = perBlock[block];
    ++sums.elements;
    if (isFlipped(t, scale)) {
      ++sums.flipped;
      return;  // a flipped element has no finite distortion; it is counted, not averaged
    }
    const double areaRatio = t.sigmaProduct / (scale * scale);
    sums.angle += t.domainArea * t.angle;
    sums.area += t.domainArea * 0.5 * (areaRatio + 1.0 / areaRatio);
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
