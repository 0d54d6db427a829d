#include "cubist/baker/map/carry/map_carry.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "cubist/engine/error.h"
#include "cubist/baker/common/dirichlet_system.h"
#include "cubist/baker/common/edge_key.h"
#include "cubist/baker/common/union_find.h"
#include "cubist/baker/common/uv_locator.h"

namespace cubist {
namespace {

// The grid quads around a set of vertices only one polycube has: a region that is either a disc
// (one boundary loop, every vertex on it also on the other polycube) or something else, which
// is filled harmonically instead.
struct Region {
  std::vector<uint32_t> quads;
  std::vector<uint32_t> loop;  // boundary vertices in order, the region on their left
};

// Regions of `grid` around the vertices marked `only`, by the quads they touch.
std::vector<Region> regionsAround(const GridSurface& grid, const std::vector<uint8_t>& only) {
  const std::size_t count = grid.domain.positions.size();
  detail::UnionFind sets(count);
  for (const auto& quad : grid.domain.quads) {
    int first = -1;
    for (uint32_t v : quad)
      if (only[v]) {
        if (first < 0) first = int(v);
        else sets.unite(v, uint32_t(first));
      }
  }
  std::unordered_map<uint32_t, uint32_t> regionOfRoot;
  std::vector<Region> regions;
  for (uint32_t q = 0; q < grid.domain.quads.size(); ++q)
    for (uint32_t v : grid.domain.quads[q])
      if (only[v]) {
        const auto [it, inserted] = regionOfRoot.try_emplace(sets.find(v), uint32_t(regions.size()));
        if (inserted) regions.emplace_back();
        regions[it->second].quads.push_back(q);
        break;
      }
  for (Region& region : regions) {
    // Boundary edges are met once among the region's quads, in their counter-clockwise order.
    std::unordered_map<uint64_t, int> edgeCount;
    for (uint32_t q : region.quads)
      for (int k = 0; k < 4; ++k)
        ++edgeCount[detail::undirectedEdgeKey(grid.domain.quads[q][std::size_t(k)], grid.domain.quads[q][std::size_t((k + 1) % 4)])];
    std::unordered_map<uint32_t, uint32_t> next;
    bool simple = true;
    for (uint32_t q : region.quads)
      for (int k = 0; k < 4; ++k) {
        const uint32_t a = grid.domain.quads[q][std::size_t(k)], b = grid.domain.quads[q][std::size_t((k + 1) % 4)];
        if (edgeCount[detail::undirectedEdgeKey(a, b)] != 1) continue;
        if (only[a] || only[b] || !next.emplace(a, b).second) simple = false;
      }
    if (!simple || next.empty()) continue;
    const uint32_t start = next.begin()->first;
    uint32_t v = start;
    do {
      region.loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) break;
      v = it->second;
    } while (v != start && region.loop.size() <= next.size());
    if (v != start || region.loop.size() != next.size()) region.loop.clear();  // more than one loop
  }
  return regions;
}

// The region's vertices in the unit disc (Tutte's embedding with the mean-value weights of
// `shape`, the loop on the circle by its length on P), indexed by grid vertex.
std::unordered_map<uint32_t, glm::dvec2> discLayout(const GridSurface& grid, const Region& region,
                                                    const std::vector<glm::dvec3>& shape) {
  std::unordered_map<uint32_t, glm::dvec2> uv;
  const auto& P = grid.domain.positions;
  std::vector<double> along(region.loop.size() + 1, 0.0);
  for (std::size_t i = 0; i < region.loop.size(); ++i)
    along[i + 1] = along[i] + glm::length(P[region.loop[(i + 1) % region.loop.size()]] - P[region.loop[i]]);
  for (std::size_t i = 0; i < region.loop.size(); ++i) {
    const double angle = 2.0 * M_PI * along[i] / along.back();
    uv[region.loop[i]] = {std::cos(angle), std::sin(angle)};
  }
  std::unordered_map<uint32_t, int> inner;
  for (uint32_t q : region.quads)
    for (uint32_t v : grid.domain.quads[q])
      if (!uv.count(v)) inner.try_emplace(v, int(inner.size()));
  if (inner.empty()) return uv;
  // Mean-value weights of `shape`: at each quad's corner, tan(half its angle) over the length
  // of each of the corner's two edges (positive, so the layout is one to one). A map's image
  // can bring two corners together (a captured tip): lengths are floored at a millionth of the
  // region's mean edge, and should the system still be singular, Tutte's uniform weights
  // (always solvable for a disc) lay it out instead.
  double meanEdge = 0.0;
  for (uint32_t q : region.quads)
    for (int k = 0; k < 4; ++k)
      meanEdge += glm::length(shape[grid.domain.quads[q][std::size_t((k + 1) % 4)]] - shape[grid.domain.quads[q][std::size_t(k)]]);
  const double shortest = std::max(1e-6 * meanEdge / double(4 * region.quads.size()), 1e-300);
  const auto solve = [&](bool uniform, Eigen::SparseLU<Eigen::SparseMatrix<double>>& solver) {
    detail::DirichletSystem system(Eigen::Index(inner.size()), 2);
    const auto add = [&](uint32_t i, uint32_t j, double weight) {
      const auto row = inner.find(i);
      if (row == inner.end()) return;
      const auto column = inner.find(j);
      system.couple(row->second, column == inner.end() ? -1 : column->second, weight, [&] { return uv[j]; });
    };
    for (uint32_t q : region.quads)
      for (int k = 0; k < 4; ++k) {
        const auto& quad = grid.domain.quads[q];
        const uint32_t i = quad[std::size_t(k)], a = quad[std::size_t((k + 1) % 4)], b = quad[std::size_t((k + 3) % 4)];
        if (uniform) {
          add(i, a, 1.0);
          add(i, b, 1.0);
          continue;
        }
        const glm::dvec3 ea = shape[a] - shape[i], eb = shape[b] - shape[i];
        const double la = std::max(glm::length(ea), shortest), lb = std::max(glm::length(eb), shortest);
        const double angle = std::acos(std::clamp(glm::dot(ea, eb) / (la * lb), -1.0, 1.0));
        const double t = std::tan(0.5 * std::clamp(angle, 1e-6, M_PI - 1e-6));
        add(i, a, t / la);
        add(i, b, t / lb);
      }
    solver.compute(system.matrix());  // mean-value weights are not symmetric
    return system.rhs();
  };
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  Eigen::MatrixXd rhs = solve(false, solver);
  if (solver.info() != Eigen::Success) rhs = solve(true, solver);
  CUBIST_ASSERT(solver.info() == Eigen::Success, "a disc's Tutte layout with uniform weights is solvable");
  const Eigen::MatrixXd x = solver.solve(rhs);
  for (const auto& [v, row] : inner) uv[v] = {x(row, 0), x(row, 1)};
  return uv;
}

// A laid-out region as a planar triangulation numbered on its own, for the UV locator.
struct DiscTriangulation {
  std::vector<glm::dvec2> uv;                      // per local vertex
  std::vector<uint32_t> vertex;                    // local vertex -> grid vertex
  std::vector<std::array<uint32_t, 3>> triangles;  // by local vertices, two per quad
};

DiscTriangulation discTriangulation(const GridSurface& grid, const Region& region,
                                    const std::unordered_map<uint32_t, glm::dvec2>& uv) {
  DiscTriangulation disc;
  std::unordered_map<uint32_t, uint32_t> local;
  const auto localOf = [&](uint32_t v) {
    const auto [at, added] = local.emplace(v, uint32_t(disc.vertex.size()));
    if (added) {
      disc.vertex.push_back(v);
      disc.uv.push_back(uv.at(v));
    }
    return at->second;
  };
  for (uint32_t q : region.quads) {
    const auto& quad = grid.domain.quads[q];
    const uint32_t a = localOf(quad[0]), b = localOf(quad[1]), c = localOf(quad[2]), d = localOf(quad[3]);
    disc.triangles.push_back({a, b, c});
    disc.triangles.push_back({a, c, d});
  }
  return disc;
}

// The vertices marked `unknown` filled from their neighbours by the uniform Laplacian (the grid
// is uniform on P) in 3D, then projected onto M. Each of their regions borders carried
// vertices only, so the solve is the same whether or not other regions are in it. Throws
// InputError where a region has no carried vertex to be filled from.
void fillHarmonically(const SurfaceQuery& meshQuery, const PolycubeSurface& surface, const GridSurface& grid,
                      const std::vector<uint8_t>& unknown, MapSamples& map) {
  const std::size_t count = grid.domain.positions.size();
  std::vector<int> index(count, -1);
  int unknowns = 0;
  for (uint32_t v = 0; v < count; ++v)
    if (unknown[v]) index[v] = unknowns++;
  // Each edge is met once from each of its two quads, which only doubles every weight.
  detail::DirichletSystem system(unknowns, 3);
  for (const auto& quad : grid.domain.quads)
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = quad[std::size_t(k)], b = quad[std::size_t((k + 1) % 4)];
      for (const auto& [i, j] : {std::pair{a, b}, std::pair{b, a}})
        if (index[i] >= 0) system.couple(index[i], index[j], 1.0, [&] { return map.position[j]; });
    }
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system.matrix());
  if (solver.info() != Eigen::Success) {
    // Singular: some part of the polycube has no carried vertex to be filled from.
    for (uint32_t v = 0; v < count; ++v)
      if (index[v] >= 0) {
        const glm::ivec3 cell = surface.squareCell[surface.quadSquare[grid.vertexBaseFace[v]]];
        throw InputError("the polycube's part at cell [" + std::to_string(cell.x) + "," + std::to_string(cell.y) +
                         "," + std::to_string(cell.z) +
                         "] shares no point with the unsimplified polycube the map is made on; remove "
                         "\"unsimplified\" from polycube.json to map this polycube directly");
      }
  }
  const Eigen::MatrixXd filled = solver.solve(system.rhs());
  for (uint32_t v = 0; v < count; ++v) {
    if (index[v] < 0) continue;
    const std::optional<SurfacePoint> onMesh =
        meshQuery.closestPoint(glm::dvec3(filled(index[v], 0), filled(index[v], 1), filled(index[v], 2)));
    CUBIST_ASSERT(onMesh.has_value(), "a closest point on M exists");
    map.position[v] = onMesh->point;
    map.meshTriangle[v] = onMesh->triangle;
  }
}

// Sets the image of target vertex v to the closest point of M to x.
void projectOnto(const SurfaceQuery& meshQuery, MapSamples& map, uint32_t v, const glm::dvec3& x) {
  const std::optional<SurfacePoint> onMesh = meshQuery.closestPoint(x);
  CUBIST_ASSERT(onMesh.has_value(), "a closest point on M exists");
  map.position[v] = onMesh->point;
  map.meshTriangle[v] = onMesh->triangle;
}

// The region's loop as lattice keys, rotated (with the loop) to start at its least key, so that
// the two grids' loops compare.
std::vector<uint64_t> loopKeys(const Polycube& polycube, const GridSurface& grid, Region& region) {
  std::vector<uint64_t> keys;
  for (uint32_t v : region.loop) keys.push_back(gridLatticeKey(polycube, grid.resolution, grid.domain.positions[v]));
  if (keys.empty()) return keys;
  const std::size_t first = std::size_t(std::min_element(keys.begin(), keys.end()) - keys.begin());
  std::rotate(keys.begin(), keys.begin() + std::ptrdiff_t(first), keys.end());
  std::rotate(region.loop.begin(), region.loop.begin() + std::ptrdiff_t(first), region.loop.end());
  return keys;
}

// The side carried from: its grid, its map and which of its vertices the target grid lacks.
struct CarrySide {
  const GridSurface& grid;
  const MapSamples& map;
  const std::vector<uint8_t>& only;
};

// What only `to` has in one region laid onto what only `from` has in its counterpart, through
// the unit disc: `to`'s region as it lies on P, `from`'s as its image lies on M.
void carryThroughDisc(const SurfaceQuery& meshQuery, const CarrySide& from, const Region& fromRegion,
                      const GridSurface& toGrid, const Region& toRegion, const std::vector<uint8_t>& fromHeld,
                      CarriedMap& carried, std::vector<uint8_t>& harmonic) {
  const std::vector<uint8_t>& onlyTo = carried.filledVertex;
  const std::unordered_map<uint32_t, glm::dvec2> toUv = discLayout(toGrid, toRegion, toGrid.domain.positions),
                                                 fromUv = discLayout(from.grid, fromRegion, from.map.position);
  const DiscTriangulation disc = discTriangulation(from.grid, fromRegion, fromUv);
  const detail::UvLocator locator(disc.uv, disc.triangles);
  for (const auto& [v, uv] : toUv) {
    if (!onlyTo[v]) continue;  // on the loop, or shared inside the region: carried as it is
    const detail::UvLocator::Location at = locator.locate(uv);
    const std::array<uint32_t, 3>& t = disc.triangles[at.triangle];
    const glm::dvec3& w = at.barycentric;
    projectOnto(meshQuery, carried.map, v,
                w.x * from.map.position[disc.vertex[t[0]]] + w.y * from.map.position[disc.vertex[t[1]]] +
                    w.z * from.map.position[disc.vertex[t[2]]]);
    harmonic[v] = 0;
  }
  // A held tip interpolated would be cut off by a chord: the nearest target vertex takes it.
  for (const auto& [w, uv] : fromUv) {
    if (fromHeld.empty() || !fromHeld[w] || !from.only[w]) continue;
    constexpr uint32_t kNone = 0xffffffffu;
    uint32_t nearest = kNone;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [v, at] : toUv)
      if (onlyTo[v] && !carried.held[v] && glm::dot(at - uv, at - uv) < best) {
        best = glm::dot(at - uv, at - uv);
        nearest = v;
      }
    if (nearest == kNone) continue;
    carried.map.position[nearest] = from.map.position[w];
    carried.map.meshTriangle[nearest] = from.map.meshTriangle[w];
    carried.held[nearest] = 1;
  }
}

}  // namespace

CarriedMap carryMap(const SurfaceQuery& meshQuery, const Polycube& from,
                    const GridSurface& fromGrid, const MapSamples& fromMap, const Polycube& to,
                    const PolycubeSurface& toSurface, const GridSurface& toGrid,
                    const std::vector<uint8_t>& fromHeld) {
  CUBIST_ASSERT(from.cellSize == to.cellSize && from.origin == to.origin && from.rotation == to.rotation &&
                    from.baseSplit == to.baseSplit && fromGrid.resolution == toGrid.resolution,
                "a map is carried between polycubes on one lattice");
  const std::size_t fromCount = fromGrid.domain.positions.size();
  std::vector<uint64_t> fromKeys(fromCount);
  std::unordered_map<uint64_t, uint32_t> fromVertexOfKey;
  fromVertexOfKey.reserve(fromCount);
  for (uint32_t w = 0; w < fromCount; ++w) {
    fromKeys[w] = gridLatticeKey(from, fromGrid.resolution, fromGrid.domain.positions[w]);
    fromVertexOfKey.emplace(fromKeys[w], w);
  }

  const std::size_t count = toGrid.domain.positions.size();
  CarriedMap carried;
  carried.map.position.resize(count);
  carried.map.meshTriangle.resize(count);
  std::unordered_map<uint64_t, uint32_t> toVertexOfKey;
  toVertexOfKey.reserve(count);
  carried.held.assign(count, 0);
  carried.filledVertex.assign(count, 0);
  for (uint32_t v = 0; v < count; ++v) {
    const uint64_t key = gridLatticeKey(to, toGrid.resolution, toGrid.domain.positions[v]);
    toVertexOfKey.emplace(key, v);
    const auto it = fromVertexOfKey.find(key);
    if (it != fromVertexOfKey.end()) {
      carried.map.position[v] = fromMap.position[it->second];
      carried.map.meshTriangle[v] = fromMap.meshTriangle[it->second];
      carried.held[v] = fromHeld.empty() ? 0 : fromHeld[it->second];
      ++carried.kept;
    } else {
      carried.filledVertex[v] = 1;
      ++carried.filled;
    }
  }
  if (carried.filled == 0) return carried;

  // Where the squares only `to` has and those only `from` has are discs within one loop of
  // shared vertices, the one is laid onto the other through the unit disc and the map carried
  // through that: what a harmonic filling would leave bare (a tip under a flattened step) is
  // still covered.
  std::vector<uint8_t> onlyFrom(fromCount, 0);
  for (uint32_t w = 0; w < fromCount; ++w) onlyFrom[w] = !toVertexOfKey.count(fromKeys[w]);
  std::vector<Region> toRegions = regionsAround(toGrid, carried.filledVertex),
                      fromRegions = regionsAround(fromGrid, onlyFrom);
  std::unordered_map<uint64_t, std::size_t> fromRegionOfFirstKey;
  std::vector<std::vector<uint64_t>> fromLoops;
  for (std::size_t r = 0; r < fromRegions.size(); ++r) {
    fromLoops.push_back(loopKeys(from, fromGrid, fromRegions[r]));
    if (!fromLoops.back().empty()) fromRegionOfFirstKey.emplace(fromLoops.back().front(), r);
  }
  // Vertices to fill harmonically: those of regions with no disc counterpart.
  std::vector<uint8_t> harmonic = carried.filledVertex;
  const CarrySide fromSide{fromGrid, fromMap, onlyFrom};
  for (Region& region : toRegions) {
    const std::vector<uint64_t> keys = loopKeys(to, toGrid, region);
    const auto match = keys.empty() ? fromRegionOfFirstKey.end() : fromRegionOfFirstKey.find(keys.front());
    if (match == fromRegionOfFirstKey.end() || fromLoops[match->second] != keys) {
      ++carried.harmonicRegions;
      continue;
    }
    carryThroughDisc(meshQuery, fromSide, fromRegions[match->second], toGrid, region, fromHeld, carried, harmonic);
    ++carried.discRegions;
  }
  if (carried.harmonicRegions > 0) fillHarmonically(meshQuery, toSurface, toGrid, harmonic, carried.map);
  return carried;
}

}  // namespace cubist
