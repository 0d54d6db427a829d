// Two-sided distances between M and a quad or triangle surface (surface_distance.h).
#include "cubist/baker/common/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "cubist/baker/common/surface_query.h"

namespace cubist {
namespace {

// The largest distance from `items`' samples (samples(i): an array of points) to `to`. With
// `squares`, every sample is measured and squares[i] is the sum of item i's squared distances,
// so that the caller adds them up in one order, whatever the threads.
template <class Samples>
double sampleDistances(const SurfaceQuery& to, double diagonal, std::size_t items, const Samples& samples,
                       std::vector<double>* squares) {
  if (squares) squares->assign(items, 0.0);
  double largest = 0.0;
#pragma omp parallel reduction(max : largest)
  {
    CoherentClosestPoint closest(to, diagonal);
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < items; ++i) {
      double sum = 0.0;
      for (const glm::dvec3& p : samples(i)) {
        if (squares) {
          const double d = closest(p).distance;
          largest = std::max(largest, d);
          sum += d * d;
        } else if (closest.distanceBound(p) > largest) {
          // Only the largest distance is wanted: a point that cannot be farther than the
          // largest so far needs no search (on a fine grid, most of them).
          largest = std::max(largest, closest(p).distance);
        }
      }
      if (squares) (*squares)[i] = sum;
    }
  }
  return largest;
}

// Both directions' largest distances (and the pooled RMS), relative to M's diagonal: M's
// samples to the surface, the surface's (surfaceSamples(i), samplesPerItem of them) to M.
template <class SurfaceSamples>
SurfaceDistance twoSided(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const SurfaceQuery& surfaceQuery,
                         std::size_t surfaceItems, std::size_t samplesPerItem, const SurfaceSamples& surfaceSamples,
                         DistanceStatistics statistics) {
  const double diagonal = boundingBox(mesh.positions).diagonal();
  const bool rms = statistics == DistanceStatistics::largestAndRms;
  std::vector<double> meshSquares, surfaceSquares;
  const std::size_t meshItems = mesh.positions.size() + mesh.triangles.size();
  const auto meshSamples = [&](std::size_t i) { return std::array<glm::dvec3, 1>{meshDistanceSample(mesh, i)}; };
  const double toSurface =
      sampleDistances(surfaceQuery, diagonal, meshItems, meshSamples, rms ? &meshSquares : nullptr);
  const double toMesh =
      sampleDistances(meshQuery, diagonal, surfaceItems, surfaceSamples, rms ? &surfaceSquares : nullptr);
  SurfaceDistance d;
  d.meshToSurface = toSurface / diagonal;
  d.surfaceToMesh = toMesh / diagonal;
  d.hausdorff = std::max(d.meshToSurface, d.surfaceToMesh);
  if (rms) {
    const double sum = std::accumulate(meshSquares.begin(), meshSquares.end(), 0.0) +
                       std::accumulate(surfaceSquares.begin(), surfaceSquares.end(), 0.0);
    d.rms = std::sqrt(sum / double(meshItems + samplesPerItem * surfaceItems)) / diagonal;
  }
  return d;
}

}  // namespace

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

std::vector<glm::dvec3> triangleDistanceSamples(const TriangleMesh& surface) {
  const auto& x = surface.positions;
  std::vector<glm::dvec3> samples = x;
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(3 * surface.triangles.size());
  for (const auto& f : surface.triangles) {
    samples.push_back((x[f[0]] + x[f[1]] + x[f[2]]) / 3.0);
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(f[k], f[(k + 1) % 3]));
  }
  // An edge once, not once per triangle beside it: every sample stands for about as much of
  // the surface in the RMS.
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) samples.push_back(0.5 * (x[a] + x[b]));
  return samples;
}

SurfaceDistance measureSurfaceDistance(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const QuadMesh& dense,
                                       DistanceStatistics statistics) {
  const SurfaceQuery denseQuery(dense, BvhQuality::quick);
  return twoSided(mesh, meshQuery, denseQuery, dense.quads.size(), 4,
                  [&](std::size_t q) { return quadDistanceSamples(dense, q); }, statistics);
}

SurfaceDistance measureSurfaceDistance(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                       const TriangleMesh& surface, DistanceStatistics statistics) {
  const SurfaceQuery surfaceQuery(surface, BvhQuality::quick);
  const std::vector<glm::dvec3> samples = triangleDistanceSamples(surface);
  return twoSided(mesh, meshQuery, surfaceQuery, samples.size(), 1,
                  [&](std::size_t s) { return std::array<glm::dvec3, 1>{samples[s]}; }, statistics);
}

}  // namespace cubist
