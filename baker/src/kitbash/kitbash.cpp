// Kit-bashing's assembly (kitbash.h): the recipe checked against the parts' polycubes, the placed
// cells' union, the parts' maps, M' sampled through them, the alignment, the seam and the strokes.
#include "cubist/baker/kitbash/kitbash.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Dense>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/pipeline/bake.h"
#include "cubist/baker/pipeline/bake_inputs.h"
#include "cubist/baker/pipeline/map_pipeline.h"
#include "cubist/baker/polycube/auto_polycube.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

struct CellHash {
  std::size_t operator()(const glm::ivec3& v) const {
    const uint64_t packed = (uint64_t(uint32_t(v.x) & 0x1FFFFFu) << 42) | (uint64_t(uint32_t(v.y) & 0x1FFFFFu) << 21) |
                            uint64_t(uint32_t(v.z) & 0x1FFFFFu);
    return std::size_t(packed * 0x9E3779B97F4A7C15ull ^ (packed >> 29));
  }
};
using CellSet = std::unordered_set<glm::ivec3, CellHash>;
template <typename T> using CellMap = std::unordered_map<glm::ivec3, T, CellHash>;

std::string cellName(const glm::ivec3& c) {
  std::ostringstream out;
  out << '[' << c.x << ',' << c.y << ',' << c.z << ']';
  return out.str();
}

glm::ivec3 axisStep(uint8_t axis) {  // SquareAxis: +x, -x, +y, -y, +z, -z
  glm::ivec3 e(0);
  e[axis / 2] = (axis % 2 == 0) ? 1 : -1;
  return e;
}

glm::ivec3 floorDiv(const glm::ivec3& n, int d) {
  const auto f = [d](int x) { return x >= 0 ? x / d : -((-x + d - 1) / d); };
  return {f(n.x), f(n.y), f(n.z)};
}

// Continuous lattice coordinates of a point of a polycube's space, and back.
glm::dvec3 toLattice(const Polycube& p, const glm::dvec3& x) {
  return glm::transpose(p.rotation) * (x - p.origin) / p.cellSize;
}
glm::dvec3 fromLattice(const Polycube& p, const glm::dvec3& q) { return p.origin + p.rotation * (q * p.cellSize); }

// A part as the checks see it: its polycube, kept cells and where they go.
struct PartCells {
  const KitbashPart* spec = nullptr;
  std::string label;  // "part 'ears'"
  Polycube polycube;  // as given (the map is carried to it where it names an unsimplified one)
  CellSet sourceCells, kept;
  std::vector<glm::ivec3> keptOrder;  // in the polycube's order
  int keptGenus = 0;  // summed over the kept cells' face-connected pieces
};

// A part's map and what the assembly needs of it.
struct PartMap {
  MapMetrics metrics;
  GridSurface grid;  // on the given polycube
  std::vector<glm::dvec3> position;
  std::unordered_map<uint64_t, uint32_t> vertexOfKey;  // fine lattice point -> grid vertex
  int fineResolution = 1;                              // grid vertices per cell along an edge
  StrokeFile strokes;
};

uint64_t packKey(const glm::ivec3& k) {
  return (uint64_t(uint32_t(k.x) & 0x1FFFFFu) << 42) | (uint64_t(uint32_t(k.y) & 0x1FFFFFu) << 21) |
         uint64_t(uint32_t(k.z) & 0x1FFFFFu);
}

glm::ivec3 fineKey(const Polycube& p, int resolution, const glm::dvec3& x) {
  const glm::dvec3 q = toLattice(p, x) * double(resolution);
  return {int(std::llround(q.x)), int(std::llround(q.y)), int(std::llround(q.z))};
}

PartCells resolveCells(const KitbashRecipe& recipe, const KitbashPart& spec) {
  PartCells part;
  part.spec = &spec;
  part.label = "part '" + spec.name + "'";
  const std::string where = recipe.path.string() + ": " + part.label;
  part.polycube = readPolycube(spec.polycube);
  for (const glm::ivec3& c : part.polycube.cells) part.sourceCells.insert(c);
  CellSet wanted;
  if (spec.allCells) wanted = part.sourceCells;
  for (const glm::ivec3& c : spec.cells) {
    if (!part.sourceCells.count(c))
      throw InputError(where + ": cell " + cellName(c) + " is not in " + spec.polycube.filename().string() +
                       "; keep only cells of the part's polycube");
    wanted.insert(c);
  }
  for (std::size_t b = 0; b < spec.boxes.size(); ++b) {
    const KitbashBox& box = spec.boxes[b];
    std::size_t inBox = 0;
    for (const glm::ivec3& c : part.polycube.cells)
      if (glm::all(glm::greaterThanEqual(c, box.min)) && glm::all(glm::lessThanEqual(c, box.max))) {
        wanted.insert(c);
        ++inBox;
      }
    if (inBox == 0)
      throw InputError(where + ": boxes[" + std::to_string(b) + "] " + cellName(box.min) + ".." + cellName(box.max) +
                       " holds no cell of " + spec.polycube.filename().string() + "; check its corners");
  }
  for (const glm::ivec3& c : part.polycube.cells)
    if (wanted.count(c)) {
      part.kept.insert(c);
      part.keptOrder.push_back(c);
    }
  // The kept cells may be several pieces (two ears), each a valid polycube of its own; the
  // union's genus is expected to be the sum of theirs.
  CellSet unvisited = part.kept;
  for (const glm::ivec3& seed : part.keptOrder) {
    if (!unvisited.erase(seed)) continue;
    Polycube piece = part.polycube;
    piece.cells = {seed};
    piece.unsimplifiedAdd.clear();
    piece.unsimplifiedRemove.clear();
    for (std::size_t i = 0; i < piece.cells.size(); ++i)
      for (uint8_t axis = 0; axis < 6; ++axis)
        if (unvisited.erase(piece.cells[i] + axisStep(axis))) piece.cells.push_back(piece.cells[i] + axisStep(axis));
    part.keptGenus += buildPolycubeSurface(piece, where + "'s kept cells").genus;
  }
  return part;
}

// The placed cells of every part, checked: no cell placed twice, and no two parts whose cells
// touch only along an edge or at a corner.
struct Placed {
  std::vector<glm::ivec3> cells;                 // P' in order: part by part, each in its polycube's order
  CellMap<std::pair<uint32_t, glm::ivec3>> owner;  // P' cell -> (part, source cell)
};

Placed placeCells(const KitbashRecipe& recipe, const std::vector<PartCells>& parts) {
  Placed placed;
  const std::string where = recipe.path.string() + ": ";
  for (uint32_t p = 0; p < parts.size(); ++p) {
    const KitbashPlacement& m = parts[p].spec->placement;
    for (const glm::ivec3& c : parts[p].keptOrder) {
      glm::ivec3 lo(std::numeric_limits<int>::max());
      for (int corner = 0; corner < 8; ++corner)
        lo = glm::min(lo, m.apply(c + glm::ivec3(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1)));
      for (int a = 0; a < m.scale; ++a)
        for (int b = 0; b < m.scale; ++b)
          for (int d = 0; d < m.scale; ++d) {
            const glm::ivec3 cell = lo + glm::ivec3(a, b, d);
            const auto [it, inserted] = placed.owner.try_emplace(cell, p, c);
            if (!inserted)
              throw InputError(where + parts[p].label + " cell " + cellName(c) + " (placed at " + cellName(cell) +
                               ") overlaps " + parts[it->second.first].label + " cell " + cellName(it->second.second) +
                               "; remove one of the two cells or move a part");
            placed.cells.push_back(cell);
          }
    }
  }
  // Within the 2x2 (edge) or 2x2x2 (corner) block two cells of different parts span, they must be
  // joined by faces through filled cells of the block, or the surface is pinched there.
  for (const glm::ivec3& c : placed.cells) {
    const uint32_t part = placed.owner.at(c).first;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const glm::ivec3 d(dx, dy, dz);
          const int nonZero = (dx != 0) + (dy != 0) + (dz != 0);
          if (nonZero < 2) continue;
          const auto other = placed.owner.find(c + d);
          if (other == placed.owner.end() || other->second.first == part) continue;
          std::vector<glm::ivec3> stack{glm::ivec3(0)};
          std::vector<glm::ivec3> seen{glm::ivec3(0)};
          bool joined = false;
          while (!stack.empty() && !joined) {
            const glm::ivec3 at = stack.back();
            stack.pop_back();
            for (int axis = 0; axis < 3; ++axis) {
              if (d[axis] == 0) continue;
              glm::ivec3 next = at;
              next[axis] = at[axis] == 0 ? d[axis] : 0;
              if (std::find(seen.begin(), seen.end(), next) != seen.end() || !placed.owner.count(c + next)) continue;
              if (next == d) joined = true;
              seen.push_back(next);
              stack.push_back(next);
            }
          }
          if (!joined) {
            const std::pair<uint32_t, glm::ivec3>& a = placed.owner.at(c);
            throw InputError(where + parts[a.first].label + " cell " + cellName(a.second) + " (placed at " +
                             cellName(c) + ") touches " + parts[other->second.first].label + " cell " +
                             cellName(other->second.second) + " (at " + cellName(c + d) + ") only along " +
                             (nonZero == 2 ? "an edge" : "a corner") +
                             "; move the part so that they share a face, or not touch at all");
          }
        }
  }
  return placed;
}

// The part's map, as a bake of the part alone would make it.
PartMap partMap(const BakeSettings& settings, const PartCells& part) {
  BakeSettings s = settings;
  s.meshPath = part.spec->mesh;
  s.polycubePath = part.spec->polycube;
  s.strokesPath = part.spec->strokes;
  const MeshStage mesh = loadMeshStage(s, s.meshPath);
  const bool carried = hasUnsimplified(part.polycube);
  const Polycube mapPolycube = carried ? unsimplifiedPolycube(part.polycube) : part.polycube;
  const std::string name = part.spec->polycube.filename().string();
  const PolycubeSurface mapSurface = buildPolycubeSurface(mapPolycube, carried ? name + "'s unsimplified polycube" : name);
  const int genus = mesh.loaded.report.genus;
  checkGenus(s, mapSurface, s.meshPath, genus);
  const TriangleMesh triangles = triangulate(mapSurface.mesh);
  const StrokeStage strokes = loadStrokeStage(s, {s.strokesPath, nullptr}, mesh.loaded.mesh, triangles, genus);
  const PolycubeMapOptions options = mapOptionsFor(s, mapPolycube);
  PolycubeMapResult map = buildPolycubeMap(strokes.snapped(), mapPolycube, mapSurface, options, strokes.name);
  if (carried) {
    const PolycubeSurface surface = buildPolycubeSurface(part.polycube, name);
    map = carryPolycubeMap(map, strokes.snapped(), mapPolycube, part.polycube, surface, options);
  }
  PartMap out;
  out.metrics = map.metrics;
  out.position = map.map.position;
  out.grid = std::move(map.grid);
  out.fineResolution = part.polycube.baseSplit * out.grid.resolution;
  for (uint32_t v = 0; v < out.grid.domain.positions.size(); ++v)
    out.vertexOfKey.emplace(packKey(fineKey(part.polycube, out.fineResolution, out.grid.domain.positions[v])), v);
  out.strokes = strokes.file;
  return out;
}

// The trilinear blend of `positions` at the lattice points around `lo + t` (t in [0, 1) per
// axis), the points found through `vertexOfKey`; a corner of weight 0 is not looked up, so a point
// on a grid line or plane needs only the vertices it lies between. None where one is missing.
std::optional<glm::dvec3> trilinearAt(const std::unordered_map<uint64_t, uint32_t>& vertexOfKey,
                                      const std::vector<glm::dvec3>& positions, const glm::ivec3& lo,
                                      const glm::dvec3& t) {
  glm::dvec3 sum(0.0);
  double total = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1.0;
    glm::ivec3 at = lo;
    for (int axis = 0; axis < 3; ++axis) {
      const bool up = (corner >> axis) & 1;
      w *= up ? t[axis] : 1.0 - t[axis];
      at[axis] += up;
    }
    if (w <= 0.0) continue;
    const auto it = vertexOfKey.find(packKey(at));
    if (it == vertexOfKey.end()) return std::nullopt;
    sum += w * positions[it->second];
    total += w;
  }
  return sum / total;
}

// phi of a part at a lattice point of P' refined `resolution` times (`q` in those units): the
// point's preimage on the part's polycube, exact on its grid where the scales divide, bilinear
// between its grid vertices where they do not.
glm::dvec3 evaluate(const PartMap& map, const KitbashPlacement& m, const glm::ivec3& q, int resolution) {
  const glm::ivec3 n = m.unrotate(q - m.translation * resolution) * map.fineResolution;
  const int d = m.scale * resolution;
  const glm::ivec3 lo = floorDiv(n, d);
  const glm::ivec3 rest = n - lo * d;
  const glm::dvec3 t(double(rest.x) / double(d), double(rest.y) / double(d), double(rest.z) / double(d));
  const std::optional<glm::dvec3> at = trilinearAt(map.vertexOfKey, map.position, lo, t);
  CUBIST_ASSERT(at.has_value(), "a kept square's lattice point is on the part's grid");
  return *at;
}

// The similarity that takes `from` onto `to` in the least-squares sense (Umeyama 1991), its
// rotation pulled toward `prior` (the placement's) by `priorWeight` times the seam's own weight:
// with ||R - R0||^2 = const - 2 tr(R^T R0) the pull adds a multiple of R0 to the cross-covariance,
// so the fit stays one SVD. None where the points do not span a plane.
std::optional<Similarity> fitSimilarity(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to,
                                        const glm::dmat3& prior, double priorWeight, double minSpread) {
  if (from.size() < 3) return std::nullopt;
  Eigen::Vector3d mf = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mf += Eigen::Vector3d(from[i].x, from[i].y, from[i].z);
    mt += Eigen::Vector3d(to[i].x, to[i].y, to[i].z);
  }
  mf /= double(from.size());
  mt /= double(from.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero(), spread = Eigen::Matrix3d::Zero();
  double varFrom = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d a = Eigen::Vector3d(from[i].x, from[i].y, from[i].z) - mf;
    const Eigen::Vector3d b = Eigen::Vector3d(to[i].x, to[i].y, to[i].z) - mt;
    cov += b * a.transpose();
    spread += a * a.transpose();
    varFrom += a.squaredNorm();
  }
  double varTo = 0.0;
  for (std::size_t i = 0; i < to.size(); ++i) varTo += (Eigen::Vector3d(to[i].x, to[i].y, to[i].z) - mt).squaredNorm();
  Eigen::Matrix3d r0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r0(i, j) = prior[j][i];
  const Eigen::Matrix3d pulled = cov + priorWeight * std::sqrt(varFrom * varTo) * r0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spreads(spread);
  const Eigen::Vector3d s = spreads.eigenvalues();  // ascending
  if (s(2) <= 0.0 || std::sqrt(s(1) / s(2)) < minSpread) return std::nullopt;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(pulled, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) sign(2, 2) = -1.0;
  const Eigen::Matrix3d r = svd.matrixU() * sign * svd.matrixV().transpose();
  const double scale = (r.transpose() * cov).trace() / varFrom;
  const Eigen::Vector3d t = mt - scale * r * mf;
  Similarity out;
  out.scale = scale;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.rotation[j][i] = r(i, j);  // glm is column-major
  out.translation = {t.x(), t.y(), t.z()};
  return out;
}

// The placement as a similarity of object space: the part's polycube onto its place in P'.
Similarity placementSimilarity(const Polycube& from, const Polycube& to, const KitbashPlacement& m) {
  glm::dmat3 r(0.0);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) r[col][row] = double(m.rotation[std::size_t(row)][col]);
  Similarity s;
  s.scale = to.cellSize * double(m.scale) / from.cellSize;
  s.rotation = to.rotation * r * glm::transpose(from.rotation);
  s.translation = fromLattice(to, glm::dvec3(m.translation)) - s.scale * (s.rotation * from.origin);
  return s;
}

// Whether a point of a part's polycube lies on one of the squares it keeps on P' (a point on a
// square's edge or corner lies on every square around it).
bool onKeptSquare(const Polycube& p, const std::set<std::pair<uint64_t, int>>& keptSquares, const glm::dvec3& x) {
  const glm::dvec3 q = toLattice(p, x);
  constexpr double kTolerance = 0.05;  // of a cell: the points are snapped within a fraction of one
  const auto candidates = [&](int axis) {
    const double k = std::round(q[axis]);
    if (std::abs(q[axis] - k) <= kTolerance) return std::vector<int>{int(k) - 1, int(k)};
    return std::vector<int>{int(std::floor(q[axis]))};
  };
  for (int axis = 0; axis < 3; ++axis) {
    const double plane = std::round(q[axis]);
    if (std::abs(q[axis] - plane) > kTolerance) continue;
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side)  // the cell below the plane (its +face) or above it (its -face)
      for (int i : candidates(a))
        for (int j : candidates(b)) {
          glm::ivec3 cell(0);
          cell[axis] = int(plane) - (side == 0 ? 1 : 0);
          cell[a] = i;
          cell[b] = j;
          if (keptSquares.count({packKey(cell), 2 * axis + side})) return true;
        }
  }
  return false;
}

nlohmann::ordered_json pointJson(const glm::dvec3& p) { return nlohmann::ordered_json::array({p.x, p.y, p.z}); }

std::string strokesText(const StrokeFile& file) {
  nlohmann::ordered_json root;
  root["format"] = "cubist-strokes";
  root["version"] = kStrokesFormatVersion;
  root["control_points"] = nlohmann::ordered_json::array();
  for (const StrokeControlPoint& c : file.controlPoints)
    root["control_points"].push_back({{"mesh", pointJson(c.mesh)}, {"polycube", pointJson(c.polycube)}});
  root["strokes"] = nlohmann::ordered_json::array();
  for (const StrokeSpec& s : file.strokes) {
    nlohmann::ordered_json stroke;
    stroke["name"] = s.name;
    stroke["closed"] = s.closed;
    stroke["mesh"] = nlohmann::ordered_json::array();
    for (const glm::dvec3& p : s.meshPoints) stroke["mesh"].push_back(pointJson(p));
    stroke["polycube"] = nlohmann::ordered_json::array();
    for (const glm::dvec3& p : s.polycubePoints) stroke["polycube"].push_back(pointJson(p));
    root["strokes"].push_back(stroke);
  }
  return root.dump(1) + "\n";
}

// The seam's edges of S_n' (between quads of two parts) as chains: closed loops, and paths
// between the vertices where more than two parts meet.
std::vector<std::pair<std::vector<uint32_t>, bool>> seamChains(const QuadMesh& grid,
                                                               const std::vector<uint32_t>& quadPart) {
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> quadsOfEdge;
  for (uint32_t q = 0; q < grid.quads.size(); ++q)
    for (int e = 0; e < 4; ++e) {
      const uint32_t a = grid.quads[q][std::size_t(e)], b = grid.quads[q][std::size_t((e + 1) % 4)];
      quadsOfEdge[{std::min(a, b), std::max(a, b)}].push_back(q);
    }
  std::map<uint32_t, std::vector<uint32_t>> next;
  for (const auto& [edge, quads] : quadsOfEdge)
    if (quads.size() == 2 && quadPart[quads[0]] != quadPart[quads[1]]) {
      next[edge.first].push_back(edge.second);
      next[edge.second].push_back(edge.first);
    }
  std::set<std::pair<uint32_t, uint32_t>> used;
  const auto take = [&](uint32_t a, uint32_t b) { return used.insert({std::min(a, b), std::max(a, b)}).second; };
  std::vector<std::pair<std::vector<uint32_t>, bool>> chains;
  const auto walk = [&](uint32_t start, uint32_t first) {
    std::vector<uint32_t> chain{start};
    uint32_t prev = start, at = first;
    while (true) {
      chain.push_back(at);
      if (next[at].size() != 2) return std::make_pair(chain, false);
      const uint32_t n = next[at][0] == prev ? next[at][1] : next[at][0];
      if (!take(at, n)) {
        chain.pop_back();
        return std::make_pair(chain, n == start);
      }
      prev = at;
      at = n;
    }
  };
  for (const auto& [v, around] : next)  // paths from the junctions first
    if (around.size() != 2)
      for (uint32_t w : around)
        if (take(v, w)) chains.push_back(walk(v, w));
  for (const auto& [v, around] : next)
    for (uint32_t w : around)
      if (take(v, w)) {
        auto chain = walk(v, w);
        chain.second = true;
        chains.push_back(chain);
      }
  return chains;
}

nlohmann::json similarityJson(const Similarity& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({s.rotation[0][r], s.rotation[1][r], s.rotation[2][r]});
  return {{"scale", s.scale}, {"rotation", rows}, {"translation", {s.translation.x, s.translation.y, s.translation.z}}};
}

}  // namespace

nlohmann::json KitbashResult::report() const {
  nlohmann::json out;
  out["cells"] = polycube.cells.size();
  out["squares"] = surface.mesh.quads.size();
  out["genus"] = surface.genus;
  out["mesh_vertices"] = mesh.positions.size();
  out["mesh_triangles"] = mesh.triangles.size();
  out["seam_vertices"] = std::count(seamVertex.begin(), seamVertex.end(), uint8_t(1));
  out["seam_strokes"] = seamStrokes;
  out["strokes"] = strokes.strokes.size();
  const SeamCrease crease = seamCrease(mesh, seamVertex, 8);
  out["seam_crease_degrees"] = {{"across_seam", crease.acrossSeam * 180.0 / M_PI},
                                {"within_8_rings", crease.nearSeam * 180.0 / M_PI}};
  out["parts"] = nlohmann::json::array();
  for (const KitbashPartResult& p : parts)
    out["parts"].push_back({{"name", p.name},
                            {"kept_cells", p.keptCells},
                            {"squares", p.squares},
                            {"seam_vertices", p.seamVertices},
                            {"strokes_kept", p.strokesKept},
                            {"strokes_dropped", p.strokesDropped},
                            {"map", {{"angle_distortion", p.map.angleDistortion},
                                     {"area_distortion", p.map.areaDistortion},
                                     {"flipped_elements", p.map.flippedElements},
                                     {"hausdorff", p.map.hausdorff}}},
                            {"placed", similarityJson(p.placed)},
                            {"aligned", similarityJson(p.aligned)},
                            {"seam_residual", p.seamResidual}});
  return out;
}

SeamCrease seamCrease(const TriangleMesh& mesh, const std::vector<uint8_t>& seamVertex, int rings) {
  const std::size_t n = mesh.positions.size();
  std::vector<std::vector<uint32_t>> around(n);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) around[t[std::size_t(i)]].push_back(t[std::size_t((i + 1) % 3)]);
  std::vector<int> ring(n, -1);
  std::vector<uint32_t> front;
  for (uint32_t v = 0; v < n; ++v)
    if (seamVertex[v]) {
      ring[v] = 0;
      front.push_back(v);
    }
  for (int r = 1; r <= rings && !front.empty(); ++r) {
    std::vector<uint32_t> nextFront;
    for (uint32_t v : front)
      for (uint32_t w : around[v])
        if (ring[w] < 0) {
          ring[w] = r;
          nextFront.push_back(w);
        }
    front = std::move(nextFront);
  }
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> trianglesOfEdge;
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = mesh.triangles[t][std::size_t(i)], b = mesh.triangles[t][std::size_t((i + 1) % 3)];
      trianglesOfEdge[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  const auto normal = [&](uint32_t t) {
    const auto& tri = mesh.triangles[t];
    const glm::dvec3 c = glm::cross(mesh.positions[tri[1]] - mesh.positions[tri[0]], mesh.positions[tri[2]] - mesh.positions[tri[0]]);
    const double l = glm::length(c);
    return l > 0.0 ? c / l : c;
  };
  const auto touches = [&](uint32_t t, int maxRing, bool seam) {
    bool any = false, all = true;
    for (uint32_t v : mesh.triangles[t]) {
      any = any || ring[v] == 0;
      all = all && ring[v] >= 0 && ring[v] <= maxRing;
    }
    return seam ? any : (all && !any);
  };
  SeamCrease out;
  for (const auto& [edge, tris] : trianglesOfEdge) {
    if (tris.size() != 2) continue;
    const double angle = std::acos(std::clamp(glm::dot(normal(tris[0]), normal(tris[1])), -1.0, 1.0));
    if (touches(tris[0], rings, true) && touches(tris[1], rings, true)) out.acrossSeam = std::max(out.acrossSeam, angle);
    else if (touches(tris[0], rings, false) && touches(tris[1], rings, false)) out.nearSeam = std::max(out.nearSeam, angle);
  }
  return out;
}

namespace {

// Which part each square of P' comes from, and the squares (source cell, face) each part keeps.
struct SquareOwners {
  std::vector<uint32_t> squarePart;
  std::vector<std::set<std::pair<uint64_t, int>>> keptSquares;
};

// Every square of P' must be a square of its part's own polycube: a face cut between a kept cell
// and one left out has no mesh behind it.
SquareOwners ownSquares(const std::string& where, const std::vector<PartCells>& parts, const Placed& placed,
                        const PolycubeSurface& surface) {
  SquareOwners out;
  out.squarePart.resize(surface.squareCell.size());
  out.keptSquares.resize(parts.size());
  for (std::size_t sq = 0; sq < out.squarePart.size(); ++sq) {
    const auto& [p, source] = placed.owner.at(surface.squareCell[sq]);
    out.squarePart[sq] = p;
    const KitbashPlacement& m = parts[p].spec->placement;
    const glm::ivec3 away = m.unrotate(axisStep(surface.squareAxis[sq]));
    if (parts[p].sourceCells.count(source + away))
      throw InputError(where + parts[p].label + " cell " + cellName(source) + ": its face toward " + cellName(away) +
                       " is cut (cell " + cellName(source + away) + " is not kept) and no part covers it at " +
                       cellName(surface.squareCell[sq]) +
                       " in the new polycube; keep that cell too, or place a part against the face");
    int axis = 0;
    while (away[axis] == 0) ++axis;
    out.keptSquares[p].insert({packKey(source), 2 * axis + (away[axis] < 0)});
  }
  for (std::size_t p = 0; p < parts.size(); ++p)
    if (out.keptSquares[p].empty())
      throw InputError(where + parts[p].label + " has no square on the new polycube's surface (other parts enclose all "
                       "its cells); remove the part or move it");
  return out;
}

// P' refined, each vertex with the parts whose squares meet it (sorted) and its point through each
// of their maps, in the part's own space (raw[v][i] for partsOfVertex[v][i]).
struct PartSamples {
  GridSurface grid;
  std::vector<uint32_t> quadPart;
  std::vector<std::vector<uint32_t>> partsOfVertex;
  std::vector<std::vector<glm::dvec3>> raw;
};

PartSamples sampleParts(const KitbashResult& result, const std::vector<PartCells>& parts,
                        const std::vector<PartMap>& maps, const std::vector<uint32_t>& squarePart, int meshLevels) {
  PartSamples s;
  s.grid = refinePolycubeSurface(result.polycube, result.surface, meshLevels);
  const int r = s.grid.resolution;
  const std::size_t n = s.grid.domain.positions.size();
  s.quadPart.resize(s.grid.domain.quads.size());
  s.partsOfVertex.resize(n);
  for (uint32_t q = 0; q < s.quadPart.size(); ++q) {
    s.quadPart[q] = squarePart[result.surface.quadSquare[s.grid.quadBaseFace[q]]];
    for (uint32_t v : s.grid.domain.quads[q])
      if (std::find(s.partsOfVertex[v].begin(), s.partsOfVertex[v].end(), s.quadPart[q]) == s.partsOfVertex[v].end())
        s.partsOfVertex[v].push_back(s.quadPart[q]);
  }
  for (auto& ps : s.partsOfVertex) std::sort(ps.begin(), ps.end());
  s.raw.resize(n);
  for (uint32_t v = 0; v < n; ++v) {
    const glm::ivec3 key = fineKey(result.polycube, r, s.grid.domain.positions[v]);
    for (uint32_t p : s.partsOfVertex[v]) s.raw[v].push_back(evaluate(maps[p], parts[p].spec->placement, key, r));
  }
  return s;
}

// Vertex v through part p's map, after p's alignment.
glm::dvec3 alignedAt(const PartSamples& s, const std::vector<KitbashPartResult>& parts, uint32_t v, uint32_t p) {
  const auto& ps = s.partsOfVertex[v];
  const std::size_t i = std::size_t(std::find(ps.begin(), ps.end(), p) - ps.begin());
  return parts[p].aligned(s.raw[v][i]);
}

// The mean of v's aligned points through the parts other than p (only those aligned already,
// where `aligned` is given), and how many there were.
std::pair<glm::dvec3, int> othersMean(const PartSamples& s, const std::vector<KitbashPartResult>& parts, uint32_t v,
                                      uint32_t p, const std::vector<bool>* aligned) {
  glm::dvec3 sum(0.0);
  int count = 0;
  for (uint32_t q : s.partsOfVertex[v])
    if (q != p && (!aligned || (*aligned)[q])) {
      sum += alignedAt(s, parts, v, q);
      ++count;
    }
  return {sum / double(std::max(count, 1)), count};
}

// Alignment, part by part from the first, each to the parts already placed that it meets.
void alignParts(const std::string& where, const std::vector<PartCells>& parts, const PartSamples& s,
                const KitbashOptions& options, WarningSink& warnings, std::vector<KitbashPartResult>& results) {
  std::vector<bool> aligned(parts.size(), false);
  aligned[0] = true;
  const uint32_t n = uint32_t(s.partsOfVertex.size());
  for (std::size_t done = 1; done < parts.size(); ++done) {
    std::optional<uint32_t> nextPart;
    std::vector<glm::dvec3> from, to;
    for (uint32_t p = 0; p < parts.size() && !nextPart; ++p) {
      if (aligned[p]) continue;
      from.clear();
      to.clear();
      for (uint32_t v = 0; v < n; ++v) {
        const auto& ps = s.partsOfVertex[v];
        const auto at = std::find(ps.begin(), ps.end(), p);
        if (at == ps.end()) continue;
        const auto [target, count] = othersMean(s, results, v, p, &aligned);
        if (count == 0) continue;
        from.push_back(s.raw[v][std::size_t(at - ps.begin())]);
        to.push_back(target);
      }
      if (!from.empty()) nextPart = p;
    }
    CUBIST_ASSERT(nextPart.has_value(), "P' is one piece, so every part meets one placed before it");
    KitbashPartResult& part = results[*nextPart];
    if (const std::optional<Similarity> fit =
            fitSimilarity(from, to, part.placed.rotation, options.placementWeight, options.minSeamSpread))
      part.aligned = *fit;
    else
      warnings.warn(where + parts[*nextPart].label + ": its seam (" + std::to_string(from.size()) +
                    " vertices) does not span a plane; its placement is kept without the least-squares alignment");
    aligned[*nextPart] = true;
  }
}

// M': each vertex on its part's surface; on a seam, the midpoint of its parts'.
void placeMidpoints(const PartSamples& s, KitbashResult& result) {
  const std::size_t n = s.partsOfVertex.size();
  result.mesh.positions.resize(n);
  result.vertexPart.resize(n);
  result.seamVertex.assign(n, 0);
  for (uint32_t v = 0; v < n; ++v) {
    const auto& ps = s.partsOfVertex[v];
    glm::dvec3 sum(0.0);
    for (uint32_t p : ps) sum += alignedAt(s, result.parts, v, p);
    result.mesh.positions[v] = sum / double(ps.size());
    result.vertexPart[v] = ps.front();
    result.seamVertex[v] = ps.size() > 1;
    if (ps.size() > 1)
      for (uint32_t p : ps) {
        ++result.parts[p].seamVertices;
        const glm::dvec3 d = alignedAt(s, result.parts, v, p) - othersMean(s, result.parts, v, p, nullptr).first;
        result.parts[p].seamResidual += glm::dot(d, d);
      }
  }
  for (KitbashPartResult& p : result.parts)
    p.seamResidual = p.seamVertices ? std::sqrt(p.seamResidual / double(p.seamVertices)) : 0.0;
}

// Rings around the seam over the grid's own edges: ring[v] (-1 past `farthest`) and each ring's
// vertices, sorted.
struct SeamRings {
  std::vector<std::vector<uint32_t>> around;
  std::vector<int> ring;
  std::vector<std::vector<uint32_t>> inRing;
};

SeamRings seamRings(const GridSurface& grid, const std::vector<uint8_t>& seamVertex, int farthest) {
  const std::size_t n = grid.domain.positions.size();
  SeamRings out;
  out.around.resize(n);
  for (const auto& q : grid.domain.quads)
    for (int e = 0; e < 4; ++e) out.around[q[std::size_t(e)]].push_back(q[std::size_t((e + 1) % 4)]);
  out.ring.assign(n, -1);
  out.inRing.resize(std::size_t(farthest) + 1);
  for (uint32_t v = 0; v < n; ++v)
    if (seamVertex[v]) {
      out.ring[v] = 0;
      out.inRing[0].push_back(v);
    }
  for (int k = 1; k <= farthest; ++k)
    for (uint32_t v : out.inRing[std::size_t(k - 1)])
      for (uint32_t w : out.around[v])
        if (out.ring[w] < 0) {
          out.ring[w] = k;
          out.inRing[std::size_t(k)].push_back(w);
        }
  for (auto& vertices : out.inRing) std::sort(vertices.begin(), vertices.end());
  return out;
}

std::vector<uint32_t> ringsUpTo(const SeamRings& rings, int first, int last) {
  std::vector<uint32_t> band;
  for (int k = first; k <= last; ++k)
    band.insert(band.end(), rings.inRing[std::size_t(k)].begin(), rings.inRing[std::size_t(k)].end());
  return band;
}

// The seam's move to the midpoints spread into each side: a harmonic displacement, the seam's own
// on the seam and none past blendRings, so that a part whose cut loop is smaller than the other's
// widens over those rings instead of in its first row of quads.
void spreadSeamMove(const PartSamples& s, const SeamRings& rings, int blendRings, int steps, KitbashResult& result) {
  const std::vector<uint32_t> band = ringsUpTo(rings, 1, blendRings);
  std::unordered_map<uint32_t, uint32_t> slot;
  for (uint32_t i = 0; i < band.size(); ++i) slot.emplace(band[i], i);
  const auto seamMove = [&](uint32_t v, uint32_t p) { return result.mesh.positions[v] - alignedAt(s, result.parts, v, p); };
  std::vector<glm::dvec3> d(band.size(), glm::dvec3(0.0)), next(band.size());
  for (int step = 0; step < steps; ++step) {
    for (std::size_t i = 0; i < band.size(); ++i) {
      const uint32_t v = band[i], p = result.vertexPart[v];
      glm::dvec3 sum(0.0);
      for (uint32_t w : rings.around[v]) {
        if (rings.ring[w] == 0) sum += seamMove(w, p);
        else if (const auto it = slot.find(w); it != slot.end()) sum += d[it->second];
      }
      next[i] = sum / double(rings.around[v].size());
    }
    std::swap(d, next);
  }
  for (std::size_t i = 0; i < band.size(); ++i) result.mesh.positions[band[i]] += d[i];
}

// The crease: a fading umbrella smoothing of the rings nearest the seam.
void smoothCrease(const SeamRings& rings, const KitbashOptions& options, std::vector<glm::dvec3>& positions) {
  const std::vector<uint32_t> band = ringsUpTo(rings, 0, options.smoothingRings);
  std::vector<glm::dvec3> moved(band.size());
  for (int step = 0; step < options.smoothingSteps; ++step) {
    for (std::size_t i = 0; i < band.size(); ++i) {
      const uint32_t v = band[i];
      glm::dvec3 mean(0.0);
      for (uint32_t w : rings.around[v]) mean += positions[w];
      mean /= double(rings.around[v].size());
      const double weight = 1.0 - double(rings.ring[v]) / double(options.smoothingRings + 1);
      moved[i] = positions[v] + options.smoothingStep * weight * (mean - positions[v]);
    }
    for (std::size_t i = 0; i < band.size(); ++i) positions[band[i]] = moved[i];
  }
}

// M' at a point of P' given in P's lattice coordinates times the grid's resolution: the point
// put on the plane of its square and blended from the grid vertices around it. None off M'.
std::optional<glm::dvec3> meshPointAt(const std::unordered_map<uint64_t, uint32_t>& gridVertexOfKey,
                                      const std::vector<glm::dvec3>& positions, glm::dvec3 q) {
  int onPlane = 0;  // the axis the point is nearest a grid plane along: its square's normal
  for (int axis = 1; axis < 3; ++axis)
    if (std::abs(q[axis] - std::round(q[axis])) < std::abs(q[onPlane] - std::round(q[onPlane]))) onPlane = axis;
  q[onPlane] = std::round(q[onPlane]);
  for (int axis = 0; axis < 3; ++axis)  // on a grid line to rounding: on it, not a hair to one side
    if (std::abs(q[axis] - std::round(q[axis])) < 1e-9) q[axis] = std::round(q[axis]);
  const glm::ivec3 lo(int(std::floor(q.x)), int(std::floor(q.y)), int(std::floor(q.z)));
  return trilinearAt(gridVertexOfKey, positions, lo, q - glm::dvec3(lo));
}

// Strokes: each part's own that lie on the squares it keeps, placed on P' and carried to M'
// through the correspondence M' is made of (a stroke's mesh side is then where the part's map,
// which its strokes pinned, put its polycube side: so two strokes cross on M' where they cross on
// P', even beside a seam that moved).
void carryPartStrokes(const std::vector<PartCells>& parts, const std::vector<PartMap>& maps,
                      const SquareOwners& owners, const GridSurface& grid, KitbashResult& result) {
  const int r = grid.resolution;
  std::unordered_map<uint64_t, uint32_t> gridVertexOfKey;
  for (uint32_t v = 0; v < grid.domain.positions.size(); ++v)
    gridVertexOfKey.emplace(packKey(fineKey(result.polycube, r, grid.domain.positions[v])), v);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const KitbashPlacement& m = parts[p].spec->placement;
    glm::dmat3 rot(0.0);
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) rot[col][row] = double(m.rotation[std::size_t(row)][col]);
    for (const StrokeSpec& stroke : maps[p].strokes.strokes) {
      if (stroke.generated) continue;
      const bool kept = std::all_of(stroke.polycubePoints.begin(), stroke.polycubePoints.end(), [&](const glm::dvec3& x) {
        return onKeptSquare(parts[p].polycube, owners.keptSquares[p], x);
      });
      StrokeSpec moved;
      moved.name = parts[p].spec->name + "/" + stroke.name;
      moved.closed = stroke.closed;
      bool onMesh = kept;
      for (std::size_t i = 0; i < stroke.polycubePoints.size() && onMesh; ++i) {
        const glm::dvec3 q =
            double(m.scale) * (rot * toLattice(parts[p].polycube, stroke.polycubePoints[i])) + glm::dvec3(m.translation);
        const std::optional<glm::dvec3> onM = meshPointAt(gridVertexOfKey, result.mesh.positions, q * double(r));
        onMesh = onM.has_value();
        if (!onMesh) break;
        moved.polycubePoints.push_back(fromLattice(result.polycube, q));
        moved.meshPoints.push_back(*onM);
      }
      ++(onMesh ? result.parts[p].strokesKept : result.parts[p].strokesDropped);
      if (onMesh) result.strokes.strokes.push_back(std::move(moved));
    }
  }
}

// A stroke along each seam, and the control points a genus > 0 result needs.
void addSeamStrokes(const GridSurface& grid, const std::vector<uint32_t>& quadPart, KitbashResult& result) {
  for (const auto& [chain, closed] : seamChains(grid.domain, quadPart)) {
    StrokeSpec stroke;
    stroke.name = "seam " + std::to_string(++result.seamStrokes);
    stroke.closed = closed;
    for (uint32_t v : chain) {
      stroke.meshPoints.push_back(result.mesh.positions[v]);
      stroke.polycubePoints.push_back(grid.domain.positions[v]);
    }
    result.strokes.strokes.push_back(std::move(stroke));
  }
  if (result.surface.genus > 0) {
    const AutoStrokes automatic = automaticStrokes(result.mesh, triangulate(result.surface.mesh), result.surface.genus,
                                                   result.polycube.rotation);
    result.strokes.controlPoints = automatic.file.controlPoints;
  }
}

// P' from the placed cells, refused where its genus is not what the recipe expects.
void buildPlacedPolycube(const KitbashRecipe& recipe, const std::vector<PartCells>& parts, const Placed& placed,
                         KitbashResult& result) {
  const std::string where = recipe.path.string() + ": ";
  const Polycube& frame = parts.front().polycube;
  result.polycube.cellSize = frame.cellSize;
  result.polycube.origin = frame.origin;
  result.polycube.rotation = frame.rotation;
  result.polycube.cells = placed.cells;
  result.surface = buildPolycubeSurface(result.polycube, where + "the placed parts' polycube");
  int expectedGenus = 0;
  for (const PartCells& p : parts) expectedGenus += p.keptGenus;
  if (recipe.genus) expectedGenus = *recipe.genus;
  if (result.surface.genus != expectedGenus)
    throw InputError(where + "the placed parts' polycube has genus " + std::to_string(result.surface.genus) + ", not " +
                     std::to_string(expectedGenus) +
                     (recipe.genus ? " as 'genus' says" : " (the sum of the kept cells' genera)") +
                     "; move the parts, or give the genus the joints make in 'genus'");
}

}  // namespace

KitbashResult assembleKitbash(const KitbashRecipe& recipe, const BakeSettings& settings, const KitbashOptions& options,
                              WarningSink& warnings) {
  const std::string where = recipe.path.string() + ": ";
  std::vector<PartCells> parts;
  for (const KitbashPart& spec : recipe.parts) parts.push_back(resolveCells(recipe, spec));
  const Placed placed = placeCells(recipe, parts);
  KitbashResult result;
  buildPlacedPolycube(recipe, parts, placed, result);
  const SquareOwners owners = ownSquares(where, parts, placed, result.surface);

  // The parts' maps: the expensive step, after every check of the recipe.
  std::vector<PartMap> maps;
  for (const PartCells& p : parts) maps.push_back(partMap(settings, p));
  const PartSamples samples = sampleParts(result, parts, maps, owners.squarePart, recipe.meshLevels);

  result.parts.resize(parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p) {
    KitbashPartResult& part = result.parts[p];
    part.name = parts[p].spec->name;
    part.map = maps[p].metrics;
    part.placed = placementSimilarity(parts[p].polycube, result.polycube, parts[p].spec->placement);
    part.aligned = part.placed;
    part.keptCells = parts[p].keptOrder.size();
    part.squares = std::size_t(std::count(owners.squarePart.begin(), owners.squarePart.end(), uint32_t(p)));
  }
  alignParts(where, parts, samples, options, warnings, result.parts);
  placeMidpoints(samples, result);

  const int blendRings = options.blendRings > 0 ? options.blendRings : samples.grid.resolution;
  const SeamRings rings = seamRings(samples.grid, result.seamVertex, std::max(blendRings, options.smoothingRings));
  spreadSeamMove(samples, rings, blendRings, options.blendSteps, result);
  smoothCrease(rings, options, result.mesh.positions);
  result.mesh.triangles = triangulate(QuadMesh{{}, samples.grid.domain.quads}).triangles;

  carryPartStrokes(parts, maps, owners, samples.grid, result);
  addSeamStrokes(samples.grid, samples.quadPart, result);
  result.polycubeJson = polycubeJson(result.polycube);
  result.strokesJson = strokesText(result.strokes);
  result.strokes = parseStrokes(result.strokesJson, "kit-bashed strokes");
  return result;
}

}  // namespace cubist
