// Local untangling of the folds the smoothing leaves (see polycube_map.h).
#include <algorithm>
#include <array>
#include <iterator>

#include <glm/geometric.hpp>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/map/unfolded_flips.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/baker/map/repair/chart_repair.h"
#include "cubist/baker/map/repair/surface_untangle.h"
#include "cubist/baker/map/repair/untangle_energy.h"
#include "cubist/baker/map/mesh_projector.h"

namespace cubist {

using detail::Adjacency;
using detail::MeshProjector;
using detail::tangentialLaplacianStep;

namespace {

std::array<uint32_t, 3> triangleCorners(const GridSurface& grid, uint32_t t) {
  const auto& q = grid.domain.quads[t / 2];
  return t % 2 == 0 ? std::array<uint32_t, 3>{q[0], q[1], q[2]} : std::array<uint32_t, 3>{q[0], q[2], q[3]};
}

// A repair move may not trade a flipped triangle for one this distorted: the flip count would
// fall while the mean angle distortion jumped.
constexpr double kSliverDistortion = 1000.0;

// How one vertex's grid triangles sit on M: how many are flipped or slivers, and the sum of
// the others' angle distortion.
struct VertexFit {
  std::size_t flipped = 0;
  double distortion = 0.0;
  bool betterThan(const VertexFit& o) const {
    return flipped < o.flipped || (flipped == o.flipped && distortion < o.distortion * (1.0 - 1e-6));
  }
};

class VertexRepair {
public:
  // onM: a triangle turned over in M's unfolding counts as flipped too.
  VertexRepair(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map, const MeshProjector& projector,
               const Adjacency& neighbours, bool onM = false)
      : mesh_(mesh), grid_(grid), map_(map), projector_(projector), neighbours_(neighbours),
        scale_(gridAreaScale(grid, map)), triangles_(detail::gridTrianglesOfVertex(grid)), onM_(onM) {}

  // Moves v to the best of a few candidate positions if that fits its triangles better.
  bool improve(uint32_t v) {
    const glm::dvec3 start = map_.position[v], centroid = neighbourCentroid(v);
    const uint32_t startTriangle = map_.meshTriangle[v];
    // Each target is projected from v's own triangle and, toward a neighbour, from the
    // neighbour's too: across a claw thinner than a grid edge, v may sit on the wrong side.
    std::vector<std::vector<Target>> moves;
    for (double t : {0.25, 0.5, 0.75, 1.0}) moves.push_back({{start + t * (centroid - start), startTriangle}});
    for (uint32_t slot = neighbours_.offsets[v]; slot < neighbours_.offsets[v + 1]; ++slot) {
      const uint32_t w = neighbours_.items[slot];
      if (listedBefore(v, slot)) continue;
      for (double t : {0.25, 0.5, 0.9}) {
        moves.push_back({{start + t * (map_.position[w] - start), startTriangle}});
        moves.push_back({{start + t * (map_.position[w] - start), map_.meshTriangle[w]}});
      }
    }
    return takeBestMove({v}, moves);
  }

  // Moves a few grid vertices together, for folds no single vertex can undo: each toward its
  // neighbours' centroid, or all by the same step toward one of the first one's neighbours.
  bool improveGroup(const std::vector<uint32_t>& group) {
    std::vector<std::vector<Target>> moves;
    for (double t : {0.5, 1.0}) {
      moves.emplace_back();
      for (uint32_t v : group)
        moves.back().push_back({map_.position[v] + t * (neighbourCentroid(v) - map_.position[v]), map_.meshTriangle[v]});
    }
    const glm::dvec3 lead = map_.position[group[0]];
    for (uint32_t slot = neighbours_.offsets[group[0]]; slot < neighbours_.offsets[group[0] + 1]; ++slot) {
      if (listedBefore(group[0], slot)) continue;
      for (double t : {0.5, 0.9}) {
        const glm::dvec3 step = t * (map_.position[neighbours_.items[slot]] - lead);
        moves.emplace_back();
        for (uint32_t v : group) moves.back().push_back({map_.position[v] + step, map_.meshTriangle[v]});
      }
    }
    return takeBestMove(group, moves);
  }

  const Adjacency& trianglesOfVertex() const { return triangles_; }
  // How many of v's triangles are flipped or slivers.
  std::size_t badAt(uint32_t v) const { return fit(v).flipped; }

  // The flipped triangles among those around `vertices`.
  std::vector<uint32_t> flippedAround(const std::vector<uint32_t>& vertices) const {
    std::vector<uint32_t> around = detail::itemsOf(triangles_, vertices);
    std::erase_if(around, [&](uint32_t t) {
      return !gridTriangleQuality(mesh_, grid_, map_, t, scale_).flipped && !turnedOverOnM(t);
    });
    return around;
  }

private:
  // Where one vertex of a move goes: a point to project onto M, and the triangle to start from.
  struct Target {
    glm::dvec3 point;
    uint32_t fromTriangle;
  };

  // Tries each move (a target per vertex of `group`) and keeps the one that fits the group's
  // triangles best, if any fits better than where they are. Whether anything moved.
  bool takeBestMove(const std::vector<uint32_t>& group, const std::vector<std::vector<Target>>& moves) {
    const auto groupFit = [&] {
      VertexFit total;
      for (uint32_t v : group) {
        const VertexFit f = fit(v);
        total.flipped += f.flipped;
        total.distortion += f.distortion;
      }
      return total;
    };
    const std::size_t size = group.size();
    std::vector<glm::dvec3> start(size), bestPosition(size);
    std::vector<uint32_t> bestTriangle(size);
    for (std::size_t e = 0; e < size; ++e)
      start[e] = bestPosition[e] = map_.position[group[e]], bestTriangle[e] = map_.meshTriangle[group[e]];
    VertexFit best = groupFit();
    for (const std::vector<Target>& move : moves) {
      for (std::size_t e = 0; e < size; ++e) {
        uint32_t triangle = move[e].fromTriangle;
        map_.position[group[e]] = projector_.project(move[e].point, triangle);
        map_.meshTriangle[group[e]] = triangle;
      }
      if (const VertexFit f = groupFit(); f.betterThan(best)) {
        best = f;
        for (std::size_t e = 0; e < size; ++e)
          bestPosition[e] = map_.position[group[e]], bestTriangle[e] = map_.meshTriangle[group[e]];
      }
    }
    for (std::size_t e = 0; e < size; ++e)
      map_.position[group[e]] = bestPosition[e], map_.meshTriangle[group[e]] = bestTriangle[e];
    return bestPosition != start;
  }

  // Whether v's neighbour at `slot` is also at an earlier slot (the grid lists an interior
  // edge once per quad): the same move again can only tie, and a tie never wins.
  bool listedBefore(uint32_t v, uint32_t slot) const {
    for (uint32_t earlier = neighbours_.offsets[v]; earlier < slot; ++earlier)
      if (neighbours_.items[earlier] == neighbours_.items[slot]) return true;
    return false;
  }

  glm::dvec3 neighbourCentroid(uint32_t v) const {
    glm::dvec3 sum(0.0);
    const uint32_t first = neighbours_.offsets[v], last = neighbours_.offsets[v + 1];
    for (uint32_t slot = first; slot < last; ++slot) sum += map_.position[neighbours_.items[slot]];
    return sum / double(last - first);
  }

  VertexFit fit(uint32_t v) const {
    VertexFit f;
    for (uint32_t slot = triangles_.offsets[v]; slot < triangles_.offsets[v + 1]; ++slot) {
      const GridTriangleQuality q = gridTriangleQuality(mesh_, grid_, map_, triangles_.items[slot], scale_);
      // Unfolding a triangle into a sliver only moves the problem into the mean distortion.
      if (q.flipped || q.angleDistortion > kSliverDistortion || turnedOverOnM(triangles_.items[slot])) ++f.flipped;
      else f.distortion += q.angleDistortion;
    }
    return f;
  }

  const TriangleMesh& mesh_;
  const GridSurface& grid_;
  MapSamples& map_;
  bool turnedOverOnM(uint32_t t) const {
    return onM_ && gridTriangleTurnedOverOnM(mesh_, grid_, map_, t).value_or(false);
  }

  const MeshProjector& projector_;
  const Adjacency& neighbours_;
  const double scale_;
  const Adjacency triangles_;
  const bool onM_;
};

// The corners of the flipped triangles and `rings` rings of neighbours around them.
std::vector<uint32_t> foldRegion(const GridSurface& grid, const Adjacency& neighbours,
                                 const std::vector<uint32_t>& flipped, int rings, std::vector<uint8_t>& inRegion,
                                 const std::vector<uint8_t>& held) {
  std::vector<uint32_t> region;
  for (uint32_t t : flipped)
    for (uint32_t v : triangleCorners(grid, t))
      if (!inRegion[v]) inRegion[v] = 1, region.push_back(v);
  for (int ring = 0; ring < rings; ++ring) {
    const std::size_t size = region.size();
    for (std::size_t i = 0; i < size; ++i)
      for (uint32_t slot = neighbours.offsets[region[i]]; slot < neighbours.offsets[region[i] + 1]; ++slot)
        if (const uint32_t w = neighbours.items[slot]; !inRegion[w]) inRegion[w] = 1, region.push_back(w);
  }
  for (uint32_t v : region) inRegion[v] = 0;
  if (!held.empty()) std::erase_if(region, [&](uint32_t v) { return held[v] != 0; });
  return region;
}

// Stronger projected uniform-Laplacian steps on `region`, the rest of the grid held.
void laplacianSteps(MapSamples& map, const MeshProjector& projector, const Adjacency& neighbours,
                    const std::vector<uint32_t>& region, const UntangleOptions& options) {
  std::vector<glm::dvec3> next(region.size());
  for (int step = 0; step < options.stepsPerRound; ++step) {
    for (std::size_t i = 0; i < region.size(); ++i)
      next[i] = tangentialLaplacianStep(map.position, neighbours, projector, region[i], map.meshTriangle[region[i]],
                                        options.step);
    for (std::size_t i = 0; i < region.size(); ++i)
      map.position[region[i]] = projector.project(next[i], map.meshTriangle[region[i]]);
  }
}

// Sweeps of VertexRepair over the corners of the flipped triangles and their neighbours, pairs
// of corners and then whole quads once single vertices are stuck. A single vertex's move never
// raises the count of flipped and sliver triangles around it and touches no other triangle (a
// group's counts a triangle two of its vertices share twice, so it only nearly holds there);
// untangleMap counts the whole grid after every round and keeps the best.
void repairByVertexMoves(VertexRepair& repair, const GridSurface& grid, const Adjacency& neighbours,
                         std::vector<uint32_t> flipped, std::vector<uint8_t>& inRegion, const UntangleOptions& options,
                         const std::vector<uint8_t>& held) {
  const auto free = [&](std::vector<uint32_t> group) {
    if (!held.empty()) std::erase_if(group, [&](uint32_t v) { return held[v] != 0; });
    return group;
  };
  for (int sweep = 0; sweep < options.vertexSweeps && !flipped.empty(); ++sweep) {
    const std::vector<uint32_t> region = foldRegion(grid, neighbours, flipped, 1, inRegion, held);
    bool moved = false;
    for (uint32_t v : region) moved |= repair.improve(v);
    if (!moved)  // pairs of corners
      for (uint32_t t : flipped) {
        const auto c = triangleCorners(grid, t);
        for (int e = 0; e < 3; ++e)
          if (const auto g = free({c[e], c[(e + 1) % 3]}); !g.empty()) moved |= repair.improveGroup(g);
      }
    if (!moved)  // whole quads
      for (uint32_t t : flipped) {
        const auto& q = grid.domain.quads[t / 2];
        if (const auto g = free({q[0], q[1], q[2], q[3]}); !g.empty()) moved |= repair.improveGroup(g);
      }
    if (!moved) break;
    flipped = repair.flippedAround(region);  // only the region's triangles changed
  }
}

// One pass: the rounds of Laplacian steps and vertex moves, then those of the energy; the map
// with the fewest flips kept (the map as it was if none has fewer).
UntangleResult untanglePass(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                            const UntangleOptions& options, const std::vector<uint8_t>& held) {
  UntangleResult result;
  std::vector<uint32_t> flipped = flippedGridTriangles(mesh, grid, map);
  result.flipsBefore = result.flipsAfter = flipped.size();
  if (flipped.empty()) return result;
  if (flipped.size() > options.maxFolds) {
    result.skipped = true;
    return result;
  }

  const std::size_t n = map.position.size();
  const Adjacency neighbours = detail::gridEdgeNeighbours(grid);
  const MeshProjector projector(mesh);
  VertexRepair repair(mesh, grid, map, projector, neighbours);
  MapSamples best = map;  // the fewest flips so far
  std::vector<uint8_t> inRegion(n, 0);
  // Round 0 only repairs vertex by vertex; each later round first smooths a wider region.
  for (int round = 0; round <= options.maxRounds && !flipped.empty(); ++round) {
    if (round > 0) {
      laplacianSteps(map, projector, neighbours,
                     foldRegion(grid, neighbours, flipped, options.firstRings + round - 1, inRegion, held), options);
      flipped = flippedGridTriangles(mesh, grid, map);
    }
    if (options.vertexSweeps > 0) {
      repairByVertexMoves(repair, grid, neighbours, flipped, inRegion, options, held);
      flipped = flippedGridTriangles(mesh, grid, map);
    }
    if (flipped.size() < result.flipsAfter) {
      best = map;
      result.flipsAfter = flipped.size();
      result.rounds = round;
    }
  }
  // Tangles the vertex moves and the smoothing could not undo (such as those inside flat mesh
  // faces): the foldover-free energy over the folds and a few rings, held at its
  // edge, opens them from inside; each round widens the region. A round is kept if it leaves
  // fewer flipped and sliver triangles in its region, as a vertex move must.
  for (int round = 0; round < options.energyRounds && result.flipsAfter > 0; ++round) {
    map = best;
    flipped = flippedGridTriangles(mesh, grid, map);
    const std::vector<uint32_t> region = foldRegion(grid, neighbours, flipped, options.energyRings + round, inRegion, held);
    if (region.size() > options.energyMaxRegion) {  // each later round's is larger
      result.energySkipped = true;
      break;
    }
    const auto badAround = [&] {  // each triangle once per corner in the region
      std::size_t bad = 0;
      for (uint32_t v : region) bad += repair.badAt(v);
      return bad;
    };
    const std::size_t badBefore = badAround();
    detail::untangleByEnergy(mesh, grid, map, projector, repair.trianglesOfVertex(), region, gridAreaScale(grid, map));
    const std::size_t after = flippedGridTriangles(mesh, grid, map).size();
    if (after < result.flipsAfter && badAround() < badBefore) {
      best = map;
      result.flipsAfter = after;
      result.energyRounds = round + 1;
    }
  }
  map = std::move(best);
  return result;
}

}  // namespace

UntangleResult untangleMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                           const UntangleOptions& options, const std::vector<uint8_t>& held) {
  UntangleResult result = untanglePass(mesh, grid, map, options, held);
  // A pass from what the last one left: its fold regions are smaller, and the energy starts
  // from there, so a second pass can undo folds the first could not.
  for (int pass = 1; pass < options.passes && result.flipsAfter > 0 && !result.skipped; ++pass) {
    const UntangleResult again = untanglePass(mesh, grid, map, options, held);
    if (again.flipsAfter >= result.flipsAfter) break;
    result.rounds = again.rounds;
    result.energyRounds = again.energyRounds;
    result.energySkipped = result.energySkipped || again.energySkipped;
    result.flipsAfter = again.flipsAfter;
    result.passes = pass + 1;
  }
  return result;
}

namespace {

// How many triangles either test flips, each counted once (both lists increasing).
std::size_t countEither(const std::vector<uint32_t>& chord, const std::vector<uint32_t>& onM) {
  std::vector<uint32_t> either;
  std::set_union(chord.begin(), chord.end(), onM.begin(), onM.end(), std::back_inserter(either));
  return either.size();
}

}  // namespace

SurfaceUntangleResult untangleOnSurface(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                        const UntangleOptions& options, const std::vector<uint8_t>& held,
                                        const ChartRepairOptions* charts) {
  SurfaceUntangleResult result;
  const std::vector<uint32_t> turned = unfoldedFlips(mesh, grid, map).flipped;
  const std::vector<uint32_t> chord = flippedGridTriangles(mesh, grid, map);
  result.before = result.after = countEither(chord, turned);
  if (turned.empty() || turned.size() > options.maxFolds) return result;
  const MapSamples start = map;
  {
    const Adjacency neighbours = detail::gridEdgeNeighbours(grid);
    const MeshProjector projector(mesh);
    VertexRepair repair(mesh, grid, map, projector, neighbours, true);
    std::vector<uint8_t> inRegion(map.position.size(), 0);
    repairByVertexMoves(repair, grid, neighbours, turned, inRegion, options, held);
  }
  // Opening them on M can turn a triangle across the crease against M's normals: the vertex
  // moves and Laplacian rounds again (the energy and a second pass as well do no better here,
  // at many times the cost).
  UntangleOptions withoutEnergy = options;
  withoutEnergy.energyRounds = 0;
  withoutEnergy.passes = 1;
  untangleMap(mesh, grid, map, withoutEnergy, held);
  // The reported flip counts are the chord test's: a step after the untangling may not raise
  // them, however many it opens on M (opening many on M can still turn one against M's
  // normals), unless the charts take them back down.
  std::vector<uint32_t> chordAfter = flippedGridTriangles(mesh, grid, map);
  std::size_t repaired = 0;
  if (charts && chordAfter.size() > chord.size()) {
    repaired = repairFoldsInCharts(mesh, grid, map, *charts, options, held).repaired;
    if (repaired > 0) chordAfter = flippedGridTriangles(mesh, grid, map);
  }
  if (const std::size_t after = countEither(chordAfter, unfoldedFlips(mesh, grid, map).flipped);
      after < result.before && chordAfter.size() <= chord.size()) {
    result.after = after;
    result.kept = true;
    result.chartRepaired = repaired;
  } else {
    map = start;
  }
  return result;
}

}  // namespace cubist
