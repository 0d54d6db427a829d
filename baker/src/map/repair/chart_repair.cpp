// The folds the untangling leaves, laid out again in a chart of M around them (beyond the
// paper): see repairFoldsInCharts in polycube_map.h.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <tuple>
#include <unordered_map>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "cubist/baker/map/disc_map.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/map/unfolded_flips.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/baker/map/repair/chart_repair.h"
#include "cubist/baker/map/mesh_projector.h"
#include "cubist/baker/common/edge_key.h"

namespace cubist {
namespace {

using detail::Adjacency;

// A disc of M's triangles mapped to the unit disc by the patch maps' harmonic map (mean-value
// weights, arc-length boundary): a chart without folds whatever M's creases and saddles. (Laid
// flat by polar angle around a vertex at a saddle, the grid is folded in the chart before any
// change; laid flat across M's edges, Tutte's embedding in it folds as well.)
class DiscChart {
public:
  DiscChart(const TriangleMesh& mesh, const std::vector<uint32_t>& triangles) : mesh_(mesh), triangles_(triangles) {
    std::unordered_map<uint64_t, int> directed;
    std::unordered_map<uint32_t, int> vertices;
    for (uint32_t t : triangles) {
      const auto& f = mesh.triangles[t];
      for (int e = 0; e < 3; ++e) {
        ++directed[detail::directedEdgeKey(f[std::size_t(e)], f[std::size_t((e + 1) % 3)])];
        vertices[f[std::size_t(e)]] = 1;
      }
    }
    std::unordered_map<uint32_t, uint32_t> next;  // along the boundary, the disc on the left
    std::size_t edges = 0;
    for (const auto& [k, count] : directed) {
      if (count != 1) return;  // not manifold
      const uint32_t u = uint32_t(k >> 32), w = uint32_t(k & 0xffffffffu);
      if (directed.count(detail::directedEdgeKey(w, u))) {
        if (u < w) ++edges;
        continue;
      }
      ++edges;
      if (!next.emplace(u, w).second) return;  // the boundary touches itself
    }
    if (next.empty() || vertices.size() + triangles.size() != edges + 1) return;  // not a disc
    uint32_t start = next.begin()->first;
    for (const auto& item : next) start = std::min(start, item.first);
    std::vector<uint32_t> loop{start};
    for (uint32_t v = next.at(start); v != start; v = next.at(v)) {
      loop.push_back(v);
      if (loop.size() > next.size()) return;
    }
    if (loop.size() != next.size()) return;  // more than one boundary loop
    std::vector<std::array<uint32_t, 3>> faces;
    for (uint32_t t : triangles) faces.push_back(mesh.triangles[t]);
    uv_ = harmonicDiscMap(mesh.positions, faces, loop, circleBoundary(mesh.positions, loop));
    for (uint32_t t : triangles) inside_.emplace(t, 0);
    valid_ = true;
  }

  bool valid() const { return valid_; }
  bool contains(uint32_t t) const { return inside_.count(t) != 0; }
  glm::dvec2 toPlane(uint32_t t, const glm::dvec3& b) const {
    const auto& f = mesh_.triangles[t];
    return b[0] * uv_[f[0]] + b[1] * uv_[f[1]] + b[2] * uv_[f[2]];
  }
  bool fromPlane(const glm::dvec2& p, uint32_t& triangle, glm::dvec3& barycentric) const {
    for (uint32_t t : triangles_) {
      const auto& f = mesh_.triangles[t];
      const glm::dvec2 c0 = uv_[f[0]], e1 = uv_[f[1]] - c0, e2 = uv_[f[2]] - c0, d = p - c0;
      const double det = e1.x * e2.y - e1.y * e2.x;
      if (!(det > 0.0)) continue;
      const double s = (d.x * e2.y - d.y * e2.x) / det, r = (e1.x * d.y - e1.y * d.x) / det;
      constexpr double kSlack = 1e-9;
      if (s < -kSlack || r < -kSlack || s + r > 1.0 + kSlack) continue;
      barycentric = glm::max(glm::dvec3(1.0 - s - r, s, r), glm::dvec3(0.0));
      barycentric /= barycentric.x + barycentric.y + barycentric.z;
      triangle = t;
      return true;
    }
    return false;
  }

private:
  const TriangleMesh& mesh_;
  std::vector<uint32_t> triangles_;
  std::vector<glm::dvec2> uv_;
  std::unordered_map<uint32_t, int> inside_;
  bool valid_ = false;
};

// M's triangles within `rings` rings (sharing a vertex) of `triangles`.
std::vector<uint32_t> trianglesAround(const TriangleMesh& mesh, std::vector<uint32_t> triangles, int rings) {
  for (int ring = 0; ring < rings; ++ring) {
    std::unordered_map<uint32_t, int> corners;
    for (uint32_t t : triangles)
      for (uint32_t v : mesh.triangles[t]) corners[v] = 1;
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
      if (std::any_of(mesh.triangles[t].begin(), mesh.triangles[t].end(), [&](uint32_t v) { return corners.count(v) != 0; }))
        triangles.push_back(t);
    std::sort(triangles.begin(), triangles.end());
    triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
  }
  return triangles;
}

std::array<uint32_t, 3> cornersOf(const GridSurface& grid, uint32_t t) {
  const auto& q = grid.domain.quads[t / 2];
  return t % 2 == 0 ? std::array<uint32_t, 3>{q[0], q[1], q[2]} : std::array<uint32_t, 3>{q[0], q[2], q[3]};
}

// A grid vertex in the chart, if it lies on one of the chart's triangles.
std::optional<glm::dvec2> inChart(const DiscChart& chart, const TriangleMesh& mesh, const MapSamples& map, uint32_t v) {
  const uint32_t t = map.meshTriangle[v];
  if (!chart.contains(t)) return std::nullopt;
  const auto& f = mesh.triangles[t];
  return chart.toPlane(
      t, closestPointBarycentric(map.position[v], mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]]));
}

// The grid vertices connected to `seeds` within `radius` of `centre` in the chart (the region;
// held vertices, the seeds too, go to the edge) and their other neighbours and the far corners
// of their quads (its edge), all placed in the chart. False if the edge would leave the chart.
bool regionInCircle(const DiscChart& chart, const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                    const Adjacency& neighbours, const Adjacency& trianglesOfVertex,
                    const std::array<uint32_t, 3>& seeds, const glm::dvec2& centre, double radius,
                    const std::vector<uint8_t>& held, std::unordered_map<uint32_t, glm::dvec2>& plane,
                    std::vector<uint32_t>& region, std::vector<uint32_t>& edge) {
  plane.clear();
  region.clear();
  edge.clear();
  const auto isHeld = [&](uint32_t v) { return !held.empty() && held[v]; };
  std::vector<uint32_t> reached(seeds.begin(), seeds.end());
  for (uint32_t v : seeds) {
    plane[v] = *inChart(chart, mesh, map, v);
    (isHeld(v) ? edge : region).push_back(v);
  }
  for (std::size_t i = 0; i < reached.size(); ++i)
    for (uint32_t slot = neighbours.offsets[reached[i]]; slot < neighbours.offsets[reached[i] + 1]; ++slot) {
      const uint32_t w = neighbours.items[slot];
      if (plane.count(w)) continue;
      const std::optional<glm::dvec2> x = inChart(chart, mesh, map, w);
      if (!x) return false;
      plane[w] = *x;
      if (glm::distance(*x, centre) < radius && !isHeld(w)) {
        region.push_back(w);
        reached.push_back(w);
      } else {
        edge.push_back(w);
      }
    }
  for (uint32_t t : detail::itemsOf(trianglesOfVertex, region))
    for (uint32_t w : cornersOf(grid, t)) {  // across the quads' diagonals
      if (plane.count(w)) continue;
      const std::optional<glm::dvec2> x = inChart(chart, mesh, map, w);
      if (!x) return false;
      plane[w] = *x;
      edge.push_back(w);
    }
  return true;
}

// Tutte's embedding of the region, its edge held: each vertex at its neighbours' mean (an
// interior grid edge is listed twice each way, so the weights stay uniform). Whether every
// grid triangle among the region's faces the chart's way afterwards.
bool tutteInChart(const GridSurface& grid, const Adjacency& neighbours, const Adjacency& trianglesOfVertex,
                  const std::vector<uint32_t>& region, int sweeps, std::unordered_map<uint32_t, glm::dvec2>& plane) {
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (uint32_t v : region) {
      glm::dvec2 sum(0.0);
      for (uint32_t slot = neighbours.offsets[v]; slot < neighbours.offsets[v + 1]; ++slot)
        sum += plane.at(neighbours.items[slot]);
      plane[v] = sum / double(neighbours.offsets[v + 1] - neighbours.offsets[v]);
    }
  for (uint32_t t : detail::itemsOf(trianglesOfVertex, region)) {
    const auto c = cornersOf(grid, t);
    const glm::dvec2 a = plane.at(c[1]) - plane.at(c[0]), b = plane.at(c[2]) - plane.at(c[0]);
    if (!(a.x * b.y - a.y * b.x > 0.0)) return false;
  }
  return true;
}

}  // namespace

ChartRepairResult repairFoldsInCharts(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                      const ChartRepairOptions& options, const UntangleOptions& untangling,
                                      const std::vector<uint8_t>& held) {
  ChartRepairResult result;
  const std::vector<uint32_t> folds = flippedGridTriangles(mesh, grid, map);
  result.before = result.after = folds.size();
  if (folds.empty() || folds.size() > options.maxFolds) return result;
  std::size_t onM = unfoldedFlips(mesh, grid, map).flipped.size();
  const Adjacency neighbours = detail::gridEdgeNeighbours(grid);
  const Adjacency trianglesOfVertex = detail::gridTrianglesOfVertex(grid);
  const double scale = gridAreaScale(grid, map);
  std::unordered_map<uint32_t, glm::dvec2> plane;
  std::vector<uint32_t> region, edge;
  for (uint32_t fold : folds) {
    if (!gridTriangleQuality(mesh, grid, map, fold, scale).flipped) continue;  // an earlier repair opened it
    const std::array<uint32_t, 3> seeds = cornersOf(grid, fold);
    // M's triangles within the fewest rings around the fold's that make a disc (the corners of
    // a fold across a claw gap lie on two claws), and within more while they still do, up to
    // chartRings.
    std::optional<DiscChart> chart;
    std::vector<uint32_t> around = {map.meshTriangle[seeds[0]], map.meshTriangle[seeds[1]], map.meshTriangle[seeds[2]]};
    for (int rings = 1; rings <= options.maxChartRings; ++rings) {
      around = trianglesAround(mesh, std::move(around), 1);  // one ring more each time
      DiscChart disc(mesh, around);
      if (!disc.valid()) {
        if (chart) break;
        continue;
      }
      chart.emplace(std::move(disc));
      if (rings >= options.chartRings) break;
    }
    if (!chart) continue;
    glm::dvec2 centre(0.0);
    for (uint32_t v : seeds) centre += *inChart(*chart, mesh, map, v) / 3.0;
    // A circle of the chart keeps the region's edge nearly convex, which Tutte's embedding
    // needs: regions of the grid's own rings around a fold are far from convex there.
    for (double share : options.radii) {
      const double radius = share * (1.0 - glm::length(centre));
      if (!regionInCircle(*chart, mesh, grid, map, neighbours, trianglesOfVertex, seeds, centre, radius, held, plane, region,
                          edge))
        break;
      if (region.empty()) continue;
      if (!tutteInChart(grid, neighbours, trianglesOfVertex, region, options.sweeps, plane)) continue;
      if (++result.trials > options.maxTrials) return result;
      const MapSamples before = map;
      bool mapped = true;
      for (uint32_t v : region) {
        uint32_t t = 0;
        glm::dvec3 b;
        if (!(mapped = chart->fromPlane(plane.at(v), t, b))) break;
        const auto& f = mesh.triangles[t];
        map.position[v] = b[0] * mesh.positions[f[0]] + b[1] * mesh.positions[f[1]] + b[2] * mesh.positions[f[2]];
        map.meshTriangle[v] = t;
      }
      // Laid out without folds on M, the region can still cross a sharp crease against M's
      // normals; the untangling's vertex moves take those.
      if (mapped) untangleMap(mesh, grid, map, untangling, held);
      const std::size_t chordAfter = mapped ? flippedGridTriangles(mesh, grid, map).size() : result.after;
      const std::size_t onMAfter = mapped ? unfoldedFlips(mesh, grid, map).flipped.size() : onM;
      if (mapped && chordAfter < result.after && onMAfter <= onM) {
        result.after = chordAfter;
        onM = onMAfter;
        ++result.repaired;
        break;
      }
      map = before;
    }
  }
  return result;
}

}  // namespace cubist
