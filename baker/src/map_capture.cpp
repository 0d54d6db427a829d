// Capturing the points of M that phi's image passes by (see polycube_map.h).
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <omp.h>

#include "cubist/baker/dense_export.h"
#include "cubist/baker/polycube_map.h"
#include "cubist/baker/surface_query.h"
#include "mesh_projector.h"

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

std::vector<FarSample> farSamples(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                  double threshold) {
  const SurfaceQuery image(mappedGrid(grid, map), BvhQuality::quick);
  const double diagonal = boundingBox(mesh.positions).diagonal();
  const std::size_t samples = mesh.positions.size() + mesh.triangles.size();
  std::vector<std::vector<FarSample>> perThread(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    CoherentClosestPoint closest(image, diagonal);
    auto& far = perThread[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < samples; ++i) {
      const glm::dvec3 p = meshDistanceSample(mesh, i);
      if (closest.distanceBound(p) <= threshold) continue;
      if (const SurfacePoint onImage = closest(p); onImage.distance > threshold)
        far.push_back({onImage.distance, uint32_t(i), onImage.triangle / 2});
    }
  }
  std::vector<FarSample> far;
  for (const auto& part : perThread) far.insert(far.end(), part.begin(), part.end());
  // The farthest first; ties by sample, so the order does not depend on the threads.
  std::sort(far.begin(), far.end(), [](const FarSample& a, const FarSample& b) {
    return a.distance != b.distance ? a.distance > b.distance : a.sample < b.sample;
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

}  // namespace

CaptureResult captureUncoveredPoints(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                     const CaptureOptions& options) {
  CaptureResult result;
  const std::size_t n = map.position.size();
  result.held.assign(n, 0);
  const double threshold = options.threshold * boundingBox(mesh.positions).diagonal();
  Adjacency neighbours, trianglesOf;
  neighbours.build(n, [&](auto add) {
    for (const auto& q : grid.domain.quads)
      for (int c = 0; c < 4; ++c) add(q[c], q[(c + 1) % 4]), add(q[(c + 1) % 4], q[c]);
  });
  trianglesOf.build(n, [&](auto add) {
    for (uint32_t q = 0; q < grid.domain.quads.size(); ++q) {
      const auto& c = grid.domain.quads[q];
      add(c[0], 2 * q), add(c[0], 2 * q + 1), add(c[1], 2 * q), add(c[2], 2 * q), add(c[2], 2 * q + 1),
          add(c[3], 2 * q + 1);
    }
  });
  std::vector<uint32_t> triangleAt(mesh.positions.size(), UINT32_MAX);  // one of each vertex's triangles
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t])
      if (triangleAt[v] == UINT32_MAX) triangleAt[v] = t;
  const MeshProjector projector(mesh);
  const double scale = gridAreaScale(grid, map);
  std::vector<uint8_t> blocked(n, 0), inRegion(n, 0);

  for (int pass = 0; pass < options.passes; ++pass) {
    const std::vector<FarSample> far = farSamples(mesh, grid, map, threshold);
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
      // The nearest corner of the image quad nearest to the sample, unless it or a neighbour
      // of it holds another.
      const glm::dvec3 target = meshDistanceSample(mesh, f.sample);
      uint32_t corner = UINT32_MAX;
      double nearest = std::numeric_limits<double>::infinity();
      for (uint32_t c : grid.domain.quads[f.quad])
        if (const double d = glm::distance(map.position[c], target); !blocked[c] && d < nearest) corner = c, nearest = d;
      if (corner == UINT32_MAX) continue;
      // The corner and `rings` rings around it (less captured corners), which follow it.
      std::vector<uint32_t> region{corner}, frontier{corner};
      inRegion[corner] = 1;
      for (int ring = 0; ring < options.rings; ++ring) {
        std::vector<uint32_t> next;
        for (uint32_t v : frontier)
          for (uint32_t slot = neighbours.offsets[v]; slot < neighbours.offsets[v + 1]; ++slot)
            if (const uint32_t w = neighbours.items[slot]; !inRegion[w] && !result.held[w])
              inRegion[w] = 1, next.push_back(w), region.push_back(w);
        frontier = std::move(next);
      }
      for (uint32_t v : region) inRegion[v] = 0;
      const std::vector<uint32_t> triangles = detail::itemsOf(trianglesOf, region);
      const std::size_t badBefore = badTriangles(mesh, grid, map, triangles, scale, options.maxAngleDistortion);
      std::vector<glm::dvec3> oldPosition;
      std::vector<uint32_t> oldTriangle;
      for (uint32_t v : region) oldPosition.push_back(map.position[v]), oldTriangle.push_back(map.meshTriangle[v]);

      map.position[corner] = target;
      map.meshTriangle[corner] =
          f.sample < mesh.positions.size() ? triangleAt[f.sample] : uint32_t(f.sample - mesh.positions.size());
      // Projected uniform-Laplacian steps on the rings, the corner and the rest of the grid held.
      std::vector<glm::dvec3> moved(region.size());
      for (int step = 0; step < options.steps; ++step) {
        for (std::size_t i = 1; i < region.size(); ++i)
          moved[i] = detail::tangentialLaplacianStep(map.position, neighbours, projector, region[i],
                                                     map.meshTriangle[region[i]], options.step);
        for (std::size_t i = 1; i < region.size(); ++i)
          map.position[region[i]] = projector.project(moved[i], map.meshTriangle[region[i]]);
      }
      if (badTriangles(mesh, grid, map, triangles, scale, options.maxAngleDistortion) > badBefore + options.foldAllowance) {
        for (std::size_t i = 0; i < region.size(); ++i)
          map.position[region[i]] = oldPosition[i], map.meshTriangle[region[i]] = oldTriangle[i];
        ++result.refused;
        continue;
      }
      result.held[corner] = 1;
      blocked[corner] = 1;
      for (uint32_t slot = neighbours.offsets[corner]; slot < neighbours.offsets[corner + 1]; ++slot)
        blocked[neighbours.items[slot]] = 1;
      ++capturedThisPass;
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

}  // namespace cubist
