// Capturing the points of M that phi's image passes by (see polycube_map.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <omp.h>

#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/map/repair/capture.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/map/mesh_projector.h"
#include "cubist/baker/common/parallel_gather.h"

namespace cubist {
namespace {

using detail::Adjacency;
using detail::MeshProjector;

// A sample of M (dense_export.h's meshDistanceSample) far from the image, and the image quad
// nearest to it.
struct FarSample {
  double distance;
  uint32_t sample, quad;
};

// The samples that no grid vertex is within the threshold of. A grid vertex lies on M's
// triangle map.meshTriangle: that triangle's corners and centroid are at most their distance
// to it from the image. Only these are measured, which keeps the capture far cheaper than a
// BVH over all samples.
std::vector<uint32_t> unsureSamples(const TriangleMesh& mesh, const MapSamples& map, double threshold) {
  const std::size_t corners = mesh.positions.size(), samples = corners + mesh.triangles.size();
  std::vector<double> bound(samples, std::numeric_limits<double>::infinity());
  for (std::size_t g = 0; g < map.position.size(); ++g) {
    const uint32_t t = map.meshTriangle[g];
    for (uint32_t v : mesh.triangles[t])
      bound[v] = std::min(bound[v], glm::distance(mesh.positions[v], map.position[g]));
    bound[corners + t] = std::min(bound[corners + t], glm::distance(meshDistanceSample(mesh, corners + t), map.position[g]));
  }
  // Through the triangle inequality: a centroid from its corners, then the corners from it.
  for (int sweep = 0; sweep < 2; ++sweep)
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const glm::dvec3 centroid = meshDistanceSample(mesh, corners + t);
      for (uint32_t v : mesh.triangles[t]) {
        const double d = glm::distance(centroid, mesh.positions[v]);
        bound[corners + t] = std::min(bound[corners + t], bound[v] + d);
        bound[v] = std::min(bound[v], bound[corners + t] + d);
      }
    }
  std::vector<uint32_t> unsure;
  for (std::size_t i = 0; i < samples; ++i)
    if (bound[i] > threshold) unsure.push_back(uint32_t(i));
  if (unsure.empty()) return {};
  {
    // The rest against every grid vertex in the cells (of the threshold's size) around them.
    const auto key = [&](const glm::dvec3& p) {
      const glm::ivec3 c(glm::floor(p / threshold));
      return (uint64_t(uint32_t(c.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(c.y) & 0x1fffff) << 21) |
             uint64_t(uint32_t(c.z) & 0x1fffff);
    };
    std::unordered_map<uint64_t, std::vector<uint32_t>> near;
    for (uint32_t i : unsure) {
      const glm::dvec3 p = meshDistanceSample(mesh, i);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) near[key(p + threshold * glm::dvec3(dx, dy, dz))].push_back(i);
    }
    for (const glm::dvec3& g : map.position)
      if (const auto it = near.find(key(g)); it != near.end())
        for (uint32_t i : it->second) bound[i] = std::min(bound[i], glm::distance(meshDistanceSample(mesh, i), g));
    std::erase_if(unsure, [&](uint32_t i) { return bound[i] <= threshold; });
  }
  return unsure;
}

// Of M's distance samples, those farther than the threshold from the image, farthest first.
std::vector<FarSample> farSamples(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                  double threshold, std::size_t fewSamples) {
  const std::vector<uint32_t> unsure = unsureSamples(mesh, map, threshold);
  if (unsure.empty()) return {};
  std::vector<FarSample> far;
  if (unsure.size() <= fewSamples) {
    // So few that every image quad is cheaper than a BVH over them.
    std::vector<double> distance(unsure.size(), std::numeric_limits<double>::infinity());
    std::vector<uint32_t> quadOf(unsure.size(), 0);
    std::vector<glm::dvec3> points;
    for (uint32_t i : unsure) points.push_back(meshDistanceSample(mesh, i));
    const auto& P = map.position;
    for (uint32_t q = 0; q < grid.domain.quads.size(); ++q) {
      const auto& c = grid.domain.quads[q];
      glm::dvec3 low = glm::min(glm::min(P[c[0]], P[c[1]]), glm::min(P[c[2]], P[c[3]]));
      glm::dvec3 high = glm::max(glm::max(P[c[0]], P[c[1]]), glm::max(P[c[2]], P[c[3]]));
      for (std::size_t k = 0; k < points.size(); ++k) {
        const glm::dvec3 outside = glm::max(glm::max(low - points[k], points[k] - high), glm::dvec3(0.0));
        if (glm::dot(outside, outside) >= distance[k] * distance[k]) continue;
        for (const auto& [a, b, d] : {std::array{c[0], c[1], c[2]}, std::array{c[0], c[2], c[3]}}) {
          const glm::dvec3 w = closestPointBarycentric(points[k], P[a], P[b], P[d]);
          const double e = glm::distance(points[k], w.x * P[a] + w.y * P[b] + w.z * P[d]);
          if (e < distance[k]) distance[k] = e, quadOf[k] = q;
        }
      }
    }
    for (std::size_t k = 0; k < unsure.size(); ++k)
      if (distance[k] > threshold) far.push_back({distance[k], unsure[k], quadOf[k]});
  } else {
    const SurfaceQuery image(mappedGrid(grid, map), BvhQuality::quick);
    const double diagonal = boundingBox(mesh.positions).diagonal();
    far = detail::gatherInParallel<FarSample>(
        unsure.size(), [&] { return CoherentClosestPoint(image, diagonal); },
        [&](CoherentClosestPoint& closest, std::size_t k, std::vector<FarSample>& found) {
          const glm::dvec3 p = meshDistanceSample(mesh, unsure[k]);
          if (closest.distanceBound(p) <= threshold) return;
          if (const SurfacePoint onImage = closest(p); onImage.distance > threshold)
            found.push_back({onImage.distance, unsure[k], onImage.triangle / 2});
        });
  }
  // The farthest first; ties by sample, so the order does not depend on the threads.
  std::sort(far.begin(), far.end(), [](const FarSample& a, const FarSample& b) {
    return a.distance != b.distance ? a.distance > b.distance : a.sample < b.sample;
  });
  return far;
}

// A sample of the image (a quad's centroid or edge midpoint) far from M, and M's point nearest it.
struct FarImageSample {
  double distance;
  uint32_t quad, sample;  // sample: 0 the centroid, 1-4 the edges' midpoints
  SurfacePoint onMesh;
};

// The image's samples farther than the threshold from M, farthest first.
std::vector<FarImageSample> farImageSamples(const SurfaceQuery& meshQuery, const GridSurface& grid,
                                            const MapSamples& map, double threshold, double diagonal) {
  const auto& P = map.position;
  const auto& quads = grid.domain.quads;
  std::vector<FarImageSample> far = detail::gatherInParallel<FarImageSample>(
      quads.size(), [&] { return CoherentClosestPoint(meshQuery, diagonal); },
      [&](CoherentClosestPoint& closest, std::size_t q, std::vector<FarImageSample>& found) {
        const auto& c = quads[q];
        const std::array<glm::dvec3, 5> samples{0.25 * (P[c[0]] + P[c[1]] + P[c[2]] + P[c[3]]),
                                                0.5 * (P[c[0]] + P[c[1]]), 0.5 * (P[c[1]] + P[c[2]]),
                                                0.5 * (P[c[2]] + P[c[3]]), 0.5 * (P[c[3]] + P[c[0]])};
        for (uint32_t k = 0; k < samples.size(); ++k) {
          // The corners are on M: a sample near one of them is near M.
          double bound = std::numeric_limits<double>::infinity();
          for (uint32_t v : c) bound = std::min(bound, glm::distance(samples[k], P[v]));
          if (bound <= threshold) continue;
          if (const SurfacePoint p = closest(samples[k]); p.distance > threshold)
            found.push_back({p.distance, uint32_t(q), k, p});
        }
      });
  std::sort(far.begin(), far.end(), [](const FarImageSample& a, const FarImageSample& b) {
    if (a.distance != b.distance) return a.distance > b.distance;
    return a.quad != b.quad ? a.quad < b.quad : a.sample < b.sample;
  });
  return far;
}

// Grid triangles (2q, 2q + 1 for quad q) that are flipped or nearly degenerate: a capture may
// not make more of them.
std::size_t badTriangles(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                         const std::vector<uint32_t>& triangles, double scale, double maxAngleDistortion) {
  std::size_t bad = 0;
  for (uint32_t t : triangles) {
    const GridTriangleQuality q = gridTriangleQuality(mesh, grid, map, t, scale);
    if (q.flipped || q.angleDistortion > maxAngleDistortion) ++bad;
  }
  return bad;
}

// The corner and `rings` rings of grid neighbours around it, less held vertices; the corner first.
std::vector<uint32_t> ringsAround(const Adjacency& neighbours, uint32_t corner, int rings,
                                  const std::vector<uint8_t>& held, std::vector<uint8_t>& inRegion) {
  std::vector<uint32_t> region{corner}, frontier{corner};
  inRegion[corner] = 1;
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<uint32_t> next;
    for (uint32_t v : frontier)
      for (uint32_t slot = neighbours.offsets[v]; slot < neighbours.offsets[v + 1]; ++slot)
        if (const uint32_t w = neighbours.items[slot]; !inRegion[w] && !held[w])
          inRegion[w] = 1, next.push_back(w), region.push_back(w);
    frontier = std::move(next);
  }
  for (uint32_t v : region) inRegion[v] = 0;
  return region;
}

// One capture: a grid corner moved onto a far sample, its rings following, undone if they
// fold more than the allowance.
class Capture {
public:
  Capture(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map, const CaptureOptions& options)
      : mesh_(mesh), grid_(grid), map_(map), options_(options), projector_(mesh), scale_(gridAreaScale(grid, map)),
        neighbours_(detail::gridEdgeNeighbours(grid)), trianglesOf_(detail::gridTrianglesOfVertex(grid)),
        inRegion_(map.position.size(), 0) {}

  const Adjacency& neighbours() const { return neighbours_; }

  // Moves `corner` onto M's sample f.
  bool onto(const FarSample& f, uint32_t corner, const std::vector<uint8_t>& held) {
    const uint32_t triangle = f.sample < mesh_.positions.size() ? projector_.firstTriangleOf(f.sample)
                                                                : uint32_t(f.sample - mesh_.positions.size());
    return onto(meshDistanceSample(mesh_, f.sample), triangle, corner, held);
  }

  // Moves `corner` onto `target` (on M's triangle `triangle`) and its rings after it; whether
  // that was kept.
  bool onto(const glm::dvec3& target, uint32_t triangle, uint32_t corner, const std::vector<uint8_t>& held) {
    const std::vector<uint32_t> region = ringsAround(neighbours_, corner, options_.rings, held, inRegion_);
    const std::vector<uint32_t> triangles = detail::itemsOf(trianglesOf_, region);
    const std::size_t badBefore = badTriangles(mesh_, grid_, map_, triangles, scale_, options_.maxAngleDistortion);
    std::vector<glm::dvec3> oldPosition;
    std::vector<uint32_t> oldTriangle;
    for (uint32_t v : region) oldPosition.push_back(map_.position[v]), oldTriangle.push_back(map_.meshTriangle[v]);

    map_.position[corner] = target;
    map_.meshTriangle[corner] = triangle;
    // Projected uniform-Laplacian steps on the rings, the corner and the rest of the grid held.
    std::vector<glm::dvec3> moved(region.size());
    for (int step = 0; step < options_.steps; ++step) {
      for (std::size_t i = 1; i < region.size(); ++i)
        moved[i] = detail::tangentialLaplacianStep(map_.position, neighbours_, projector_, region[i],
                                                   map_.meshTriangle[region[i]], options_.step);
      for (std::size_t i = 1; i < region.size(); ++i)
        map_.position[region[i]] = projector_.project(moved[i], map_.meshTriangle[region[i]]);
    }
    if (badTriangles(mesh_, grid_, map_, triangles, scale_, options_.maxAngleDistortion) <=
        badBefore + options_.foldAllowance)
      return true;
    for (std::size_t i = 0; i < region.size(); ++i)
      map_.position[region[i]] = oldPosition[i], map_.meshTriangle[region[i]] = oldTriangle[i];
    return false;
  }

private:
  const TriangleMesh& mesh_;
  const GridSurface& grid_;
  MapSamples& map_;
  const CaptureOptions& options_;
  const MeshProjector projector_;
  const double scale_;
  const Adjacency neighbours_, trianglesOf_;
  std::vector<uint8_t> inRegion_;
};

// The corner of `quad` nearest to `target` that `excluded` leaves, or UINT32_MAX.
uint32_t nearestCorner(const GridSurface& grid, const MapSamples& map, uint32_t quad, const glm::dvec3& target,
                       const std::vector<uint8_t>& excluded) {
  uint32_t corner = UINT32_MAX;
  double nearest = std::numeric_limits<double>::infinity();
  for (uint32_t c : grid.domain.quads[quad])
    if (const double d = glm::distance(map.position[c], target); !excluded[c] && d < nearest) corner = c, nearest = d;
  return corner;
}

}  // namespace

CaptureResult captureUncoveredPoints(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                     const CaptureOptions& options) {
  CaptureResult result;
  const std::size_t n = map.position.size();
  result.held.assign(n, 0);
  const double diagonal = boundingBox(mesh.positions).diagonal();
  const double threshold = options.threshold * diagonal;
  Capture capture(mesh, grid, map, options);
  const Adjacency& neighbours = capture.neighbours();
  // Built when the image's samples are first measured. A quick build, not the pipeline's
  // thorough one: closest points are the same but for ties between equally close triangles,
  // which can change which corner a capture takes and so the map it leaves.
  std::optional<SurfaceQuery> meshQuery;
  std::vector<uint8_t> blocked(n, 0);  // captured corners and their neighbours
  const auto hold = [&](uint32_t corner) {
    result.held[corner] = 1;
    blocked[corner] = 1;
    for (uint32_t slot = neighbours.offsets[corner]; slot < neighbours.offsets[corner + 1]; ++slot)
      blocked[neighbours.items[slot]] = 1;
  };
  for (int pass = 0; pass < options.passes; ++pass) {
    const std::vector<FarSample> far = farSamples(mesh, grid, map, threshold, options.fewSamples);
    if (pass == 0) {
      result.uncovered = far.size();
      const std::size_t samples = mesh.positions.size() + mesh.triangles.size();
      if (double(far.size()) > options.maxUncoveredShare * double(samples)) {
        result.skipped = true;
        break;
      }
    }
    std::size_t capturedThisPass = 0;
    for (const FarSample& f : far) {
      // The nearest unblocked corner of the image quad nearest to the sample.
      const uint32_t corner = nearestCorner(grid, map, f.quad, meshDistanceSample(mesh, f.sample), blocked);
      if (corner == UINT32_MAX) continue;
      if (!capture.onto(f, corner, result.held)) {
        ++result.refused;
        continue;
      }
      hold(corner);
      ++capturedThisPass;
    }
    if (options.imageThreshold > 0.0) {
      if (!meshQuery) meshQuery.emplace(mesh, BvhQuality::quick);
      for (const FarImageSample& f : farImageSamples(*meshQuery, grid, map, options.imageThreshold * diagonal, diagonal)) {
        // Any corner not held: the quads left stretched over a gap are those around captured corners.
        const uint32_t corner = nearestCorner(grid, map, f.quad, f.onMesh.point, result.held);
        if (corner == UINT32_MAX) continue;
        if (!capture.onto(f.onMesh.point, f.onMesh.triangle, corner, result.held)) {
          ++result.refused;
          continue;
        }
        hold(corner);
        ++capturedThisPass;
        ++result.capturedImage;
      }
    }
    result.captured += capturedThisPass;
    if (capturedThisPass == 0) break;
  }
  return result;
}

std::size_t releaseFoldedCaptures(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                  std::vector<uint8_t>& held) {
  std::size_t released = 0;
  for (uint32_t t : flippedGridTriangles(mesh, grid, map))
    for (uint32_t v : grid.domain.quads[t / 2])
      if (held[v]) held[v] = 0, ++released;
  return released;
}

UntangleResult untangleHoldingCaptures(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                       const UntangleOptions& options, CaptureResult& capture) {
  if (capture.captured == 0) return untangleMap(mesh, grid, map, options);
  // A captured corner can keep a fold that no move of the vertices around it undoes: the
  // vertex moves and smoothing first, the corners left with a fold are then let go, and the
  // whole untangling runs on what is left.
  UntangleOptions vertexMovesOnly = options;
  vertexMovesOnly.energyRounds = 0;
  vertexMovesOnly.passes = 1;
  UntangleResult result = untangleMap(mesh, grid, map, vertexMovesOnly, capture.held);
  if (result.flipsAfter > 0) {
    capture.released = releaseFoldedCaptures(mesh, grid, map, capture.held);
    const UntangleResult again = untangleMap(mesh, grid, map, options, capture.held);
    result.rounds = again.rounds;
    result.energyRounds = again.energyRounds;
    result.flipsAfter = again.flipsAfter;
    result.passes = again.passes;
  }
  return result;
}

}  // namespace cubist
