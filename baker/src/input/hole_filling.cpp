// Hole filling after Liepa 2003 (see hole_filling.h). Three stages per boundary loop:
//  1. triangulate: O(n^3) dynamic programming over the loop that minimises the worst
//     dihedral angle (to the mesh and within the patch) first and the area second;
//  2. refine: split triangles whose centroid is far from all corners compared to the
//     local edge length sigma (interpolated from the hole boundary), then swap edges to
//     the Delaunay criterion, until nothing splits; so the patch gets the mesh's density;
//  3. fair: move the new vertices so that the bi-Laplacian vanishes there, which blends
//     the patch smoothly (C1) into the fixed ring around the hole;
//  4. inflate a patch that fairing laid onto the mesh (a flat sheet's hole): lift it along its
//     normal by sqrt(u), -Laplacian(u) = 4 with u = 0 on the hole (a hemisphere over a disc).
#include "cubist/baker/input/hole_filling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <glm/geometric.hpp>

#include "cubist/engine/error.h"
#include "cubist/baker/input/mesh_checks.h"
#include "cubist/baker/common/dirichlet_system.h"
#include "cubist/baker/common/edge_key.h"
#include "cubist/baker/common/surface_query.h"

namespace cubist {

namespace {

using detail::undirectedEdgeKey;
using Triangle = std::array<uint32_t, 3>;
constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

struct BoundaryLoop {
  std::vector<uint32_t> vertices;
  std::vector<uint32_t> outside;  // third vertex of the mesh face on edge (vertices[i], vertices[i+1])
};

std::vector<BoundaryLoop> boundaryLoopsWithOutside(const std::vector<Triangle>& triangles) {
  const std::vector<mesh_checks::EdgeUse> edges = mesh_checks::sortedEdgeUses(triangles);
  // A face edge a->b without a twin makes the boundary halfedge b->a. Manifold vertices
  // have at most one outgoing boundary halfedge, so "next" is a function.
  std::unordered_map<uint32_t, std::pair<uint32_t, uint32_t>> next;  // b -> (a, third vertex)
  std::vector<uint32_t> starts;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const bool single = (i == 0 || edges[i - 1].key != edges[i].key) &&
                        (i + 1 == edges.size() || edges[i + 1].key != edges[i].key);
    if (!single) continue;
    const Triangle& t = triangles[edges[i].face];
    const uint32_t c = edges[i].corner;
    next[t[(c + 1) % 3]] = {t[c], t[(c + 2) % 3]};
    starts.push_back(t[(c + 1) % 3]);
  }
  std::vector<BoundaryLoop> loops;
  std::unordered_set<uint32_t> visited;
  for (uint32_t start : starts) {
    if (visited.count(start)) continue;
    BoundaryLoop loop;
    for (uint32_t v = start; loop.vertices.empty() || v != start;) {
      CUBIST_ASSERT(loop.vertices.size() <= next.size() && visited.insert(v).second,
                    "boundary walk does not close; the mesh is not vertex-manifold");
      const auto& step = next.at(v);
      loop.vertices.push_back(v);
      loop.outside.push_back(step.second);
      v = step.first;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

glm::dvec3 unitNormal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double length = glm::length(n);
  return length > 0.0 ? n / length : glm::dvec3(0.0);
}

// Liepa's weight: the worst dihedral angle (as 1 - cos) and the total area. Angles that
// differ by less than the tolerance count as equal, so on flat holes the area decides
// instead of rounding noise.
struct Weight {
  double angle = 0.0;
  double area = 0.0;
  static Weight infinite() { return {std::numeric_limits<double>::infinity(), 0.0}; }
  bool isInfinite() const { return std::isinf(angle); }
  bool operator<(const Weight& other) const {
    constexpr double tolerance = 1e-6;
    if (std::abs(angle - other.angle) > tolerance) return angle < other.angle;
    return area < other.area;
  }
  Weight operator+(const Weight& other) const { return {std::max(angle, other.angle), area + other.area}; }
};

// Stage 1. Returns no triangles if every triangulation would repeat an existing edge.
std::vector<Triangle> triangulateHole(const std::vector<glm::dvec3>& positions, const BoundaryLoop& loop,
                                      const std::unordered_set<uint64_t>& meshEdges) {
  const std::vector<uint32_t>& v = loop.vertices;
  const std::size_t n = v.size();
  auto at = [n](std::size_t i, std::size_t k) { return i * n + k; };
  auto p = [&](std::size_t i) -> const glm::dvec3& { return positions[v[i]]; };
  // Normals of the mesh faces outside each boundary edge (the face runs v[i+1] -> v[i]).
  std::vector<glm::dvec3> outsideNormal(n);
  for (std::size_t i = 0; i < n; ++i)
    outsideNormal[i] = unitNormal(p((i + 1) % n), p(i), positions[loop.outside[i]]);
  // A chord that is already a mesh edge would become a non-manifold edge.
  std::vector<uint8_t> chordTaken(n * n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 2; k < n; ++k)
      if (!(i == 0 && k == n - 1)) chordTaken[at(i, k)] = meshEdges.count(undirectedEdgeKey(v[i], v[k])) ? 1 : 0;

  std::vector<Weight> weight(n * n);
  std::vector<uint32_t> split(n * n, kNone);
  auto neighbourNormal = [&](std::size_t i, std::size_t k) {
    if (k == i + 1) return outsideNormal[i];
    const std::size_t m = split[at(i, k)];
    return unitNormal(p(i), p(m), p(k));
  };
  for (std::size_t length = 2; length < n; ++length) {
    for (std::size_t i = 0; i + length < n; ++i) {
      const std::size_t k = i + length;
      Weight best = Weight::infinite();
      uint32_t bestM = kNone;
      if (!chordTaken[at(i, k)]) {
        for (std::size_t m = i + 1; m < k; ++m) {
          if (weight[at(i, m)].isInfinite() || weight[at(m, k)].isInfinite()) continue;
          const glm::dvec3 normal = unitNormal(p(i), p(m), p(k));
          Weight w{2.0, 0.5 * glm::length(glm::cross(p(m) - p(i), p(k) - p(i)))};
          if (normal != glm::dvec3(0.0)) {  // a flat triangle keeps the worst angle 2
            w.angle = std::max(1.0 - glm::dot(normal, neighbourNormal(i, m)),
                               1.0 - glm::dot(normal, neighbourNormal(m, k)));
            if (i == 0 && k == n - 1) w.angle = std::max(w.angle, 1.0 - glm::dot(normal, outsideNormal[n - 1]));
          }
          const Weight total = weight[at(i, m)] + weight[at(m, k)] + w;
          if (total < best) {
            best = total;
            bestM = static_cast<uint32_t>(m);
          }
        }
      }
      weight[at(i, k)] = best;
      split[at(i, k)] = bestM;
    }
  }
  std::vector<Triangle> patch;
  if (weight[at(0, n - 1)].isInfinite()) return patch;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [i, k] = stack.back();
    stack.pop_back();
    if (k < i + 2) continue;
    const std::size_t m = split[at(i, k)];
    patch.push_back({v[i], v[m], v[k]});
    stack.emplace_back(i, m);
    stack.emplace_back(m, k);
  }
  return patch;
}

double angleAt(const glm::dvec3& corner, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 u = a - corner, w = b - corner;
  return std::atan2(glm::length(glm::cross(u, w)), glm::dot(u, w));
}

// Swaps interior patch edges until every one is locally Delaunay (opposite angles sum
// to at most pi). Edges on the hole boundary and edges the mesh already has stay.
void relaxPatch(const std::vector<glm::dvec3>& positions, std::vector<Triangle>& patch,
                const std::unordered_set<uint64_t>& meshEdges) {
  std::unordered_map<uint64_t, std::array<uint32_t, 2>> faces;
  for (uint32_t t = 0; t < patch.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      auto [it, fresh] = faces.try_emplace(undirectedEdgeKey(patch[t][c], patch[t][(c + 1) % 3]), std::array{t, kNone});
      if (!fresh) it->second[1] = t;
    }
  auto replace = [&](uint64_t key, uint32_t from, uint32_t to) {
    auto& pair = faces.at(key);
    (pair[0] == from ? pair[0] : pair[1]) = to;
  };
  constexpr int maxSweeps = 50;  // Delaunay flips terminate in the plane; the cap guards 3D
  for (int sweep = 0; sweep < maxSweeps; ++sweep) {
    bool flipped = false;
    for (uint32_t t = 0; t < patch.size(); ++t) {
      for (int c = 0; c < 3; ++c) {
        const uint32_t a = patch[t][c], b = patch[t][(c + 1) % 3], x = patch[t][(c + 2) % 3];
        const auto& pair = faces.at(undirectedEdgeKey(a, b));
        const uint32_t u = pair[0] == t ? pair[1] : pair[0];
        if (u == kNone) continue;
        const Triangle& other = patch[u];
        const uint32_t y = other[0] != a && other[0] != b ? other[0] : (other[1] != a && other[1] != b ? other[1] : other[2]);
        const glm::dvec3 &pa = positions[a], &pb = positions[b], &px = positions[x], &py = positions[y];
        if (angleAt(px, pa, pb) + angleAt(py, pa, pb) <= std::numbers::pi + 1e-9) continue;
        const uint64_t diagonal = undirectedEdgeKey(x, y);
        if (faces.count(diagonal) || meshEdges.count(diagonal)) continue;
        if (glm::dot(unitNormal(px, pa, py), unitNormal(py, pb, px)) <= 0.0) continue;  // would fold
        faces.erase(undirectedEdgeKey(a, b));
        patch[t] = {x, a, y};
        patch[u] = {y, b, x};
        faces[diagonal] = {t, u};
        replace(undirectedEdgeKey(a, y), u, t);
        replace(undirectedEdgeKey(b, x), t, u);
        flipped = true;
        break;  // triangle t changed; its edges are looked at again next sweep
      }
    }
    if (!flipped) return;
  }
}

// Stage 2 (Liepa section 3.2): sigma is the local mean edge length, known at the hole
// boundary and interpolated to the centroids that become new vertices.
void refinePatch(std::vector<glm::dvec3>& positions, std::vector<double>& sigma, std::vector<Triangle>& patch,
                 const std::unordered_set<uint64_t>& meshEdges, const HoleFillingOptions& options) {
  const double alpha = options.densityFactor;
  relaxPatch(positions, patch, meshEdges);
  for (int pass = 0; pass < options.maxRefinementPasses; ++pass) {
    bool split = false;
    const std::size_t count = patch.size();
    for (std::size_t t = 0; t < count; ++t) {
      const Triangle tri = patch[t];
      const glm::dvec3 centroid = (positions[tri[0]] + positions[tri[1]] + positions[tri[2]]) / 3.0;
      const double sigmaCentroid = (sigma[tri[0]] + sigma[tri[1]] + sigma[tri[2]]) / 3.0;
      bool far = true;
      for (uint32_t corner : tri) {
        const double d = alpha * glm::length(centroid - positions[corner]);
        far = far && d > sigmaCentroid && d > sigma[corner];
      }
      if (!far) continue;
      const uint32_t c = static_cast<uint32_t>(positions.size());
      positions.push_back(centroid);
      sigma.push_back(sigmaCentroid);
      patch[t] = {tri[0], tri[1], c};
      patch.push_back({tri[1], tri[2], c});
      patch.push_back({tri[2], tri[0], c});
      split = true;
    }
    if (!split) return;
    relaxPatch(positions, patch, meshEdges);
  }
}

// Stage 3: solve L^2 x = 0 for the new vertices (uniform umbrella L); every other vertex,
// in particular the hole boundary and the ring outside it, is fixed, which makes the
// patch meet the mesh with matching tangent planes.
void fairNewVertices(TriangleMesh& mesh, std::size_t firstNewVertex) {
  const std::size_t vertexCount = mesh.positions.size();
  if (firstNewVertex >= vertexCount) return;
  // S: new vertices and their neighbours, the rows of L that L^2 needs.
  std::vector<uint8_t> inS(vertexCount, 0);
  for (std::size_t v = firstNewVertex; v < vertexCount; ++v) inS[v] = 1;
  for (const Triangle& t : mesh.triangles)
    if (t[0] >= firstNewVertex || t[1] >= firstNewVertex || t[2] >= firstNewVertex)
      for (uint32_t v : t) inS[v] = 1;
  std::unordered_map<uint32_t, std::vector<uint32_t>> neighbours;
  for (const Triangle& t : mesh.triangles)
    for (int c = 0; c < 3; ++c)
      if (inS[t[c]]) {
        auto& list = neighbours[t[c]];
        list.push_back(t[(c + 1) % 3]);
        list.push_back(t[(c + 2) % 3]);
      }
  std::vector<int> local(vertexCount, -1);
  std::vector<uint32_t> global;
  auto localIndex = [&](uint32_t v) {
    if (local[v] < 0) {
      local[v] = static_cast<int>(global.size());
      global.push_back(v);
    }
    return local[v];
  };
  std::vector<Eigen::Triplet<double>> entries;
  for (auto& [v, list] : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    const int row = localIndex(v);
    entries.emplace_back(row, row, -1.0);
    for (uint32_t w : list) entries.emplace_back(row, localIndex(w), 1.0 / static_cast<double>(list.size()));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(global.size());
  Eigen::SparseMatrix<double, Eigen::RowMajor> laplacian(n, n);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double, Eigen::RowMajor> bilaplacian = laplacian * laplacian;

  const Eigen::Index freeCount = static_cast<Eigen::Index>(vertexCount - firstNewVertex);
  auto freeIndex = [&](Eigen::Index l) -> Eigen::Index {
    const uint32_t v = global[static_cast<std::size_t>(l)];
    return v >= firstNewVertex ? static_cast<Eigen::Index>(v - firstNewVertex) : -1;
  };
  detail::DirichletSystem system(freeCount, 3);
  for (Eigen::Index row = 0; row < n; ++row) {
    const Eigen::Index r = freeIndex(row);
    if (r < 0) continue;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(bilaplacian, row); it; ++it)
      system.add(r, freeIndex(it.col()), it.value(),
                 [&] { return mesh.positions[global[static_cast<std::size_t>(it.col())]]; });
  }
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(system.matrix());
  if (solver.info() != Eigen::Success) return;  // keep the refined, unfaired patch: still valid
  const Eigen::MatrixXd x = solver.solve(system.rhs());
  if (solver.info() != Eigen::Success || !x.allFinite()) return;
  for (Eigen::Index i = 0; i < freeCount; ++i)
    mesh.positions[firstNewVertex + static_cast<std::size_t>(i)] = {x(i, 0), x(i, 1), x(i, 2)};
}

// One hole's patch: its triangles and the vertices refinement added for it (both contiguous).
struct PatchSpan {
  std::size_t firstTriangle, endTriangle, firstVertex, endVertex;
  const BoundaryLoop* loop;
};

double boxDiagonal(const std::vector<glm::dvec3>& positions, const std::vector<uint32_t>& vertices) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (uint32_t v : vertices) {
    lo = glm::min(lo, positions[v]);
    hi = glm::max(hi, positions[v]);
  }
  return glm::length(hi - lo);
}

// Whether at least half of the patch's new vertices lie within tolerance of the mesh as it
// was before filling (`original`).
bool liesOnMesh(const TriangleMesh& mesh, const SurfaceQuery& original, const PatchSpan& span,
                const HoleFillingOptions& options) {
  if (span.endVertex == span.firstVertex) return false;
  const double reach = options.onMeshTolerance * boxDiagonal(mesh.positions, span.loop->vertices);
  std::size_t near = 0;
  for (std::size_t v = span.firstVertex; v < span.endVertex; ++v)
    near += original.closestPoint(mesh.positions[v], reach).has_value() ? 1 : 0;
  return 2 * near >= span.endVertex - span.firstVertex;
}

// Stage 4: u from -Laplacian(u) = 4 (cotangent weights, clamped at zero, and barycentric
// areas) with u = 0 on the hole; each new vertex moves by inflation * sqrt(u) along the
// patch's mean normal (the patch is wound like the mesh, so that is outwards of the closed
// surface). Returns false (and moves nothing) where the solve fails.
bool inflatePatch(TriangleMesh& mesh, const PatchSpan& span, double inflation) {
  const Eigen::Index n = static_cast<Eigen::Index>(span.endVertex - span.firstVertex);
  auto unknown = [&](uint32_t v) -> Eigen::Index {
    return v >= span.firstVertex && v < span.endVertex ? static_cast<Eigen::Index>(v - span.firstVertex) : -1;
  };
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  glm::dvec3 normal(0.0);
  for (std::size_t t = span.firstTriangle; t < span.endTriangle; ++t) {
    const Triangle& tri = mesh.triangles[t];
    const glm::dvec3 p[3] = {mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]]};
    const glm::dvec3 doubleArea = glm::cross(p[1] - p[0], p[2] - p[0]);
    normal += doubleArea;
    const double area = 0.5 * glm::length(doubleArea);
    if (!(area > 0.0)) continue;
    for (int c = 0; c < 3; ++c) {
      if (const Eigen::Index i = unknown(tri[c]); i >= 0) rhs(i) += 4.0 * area / 3.0;
      // The edge opposite corner c, weighted by half the cotangent of the angle at c.
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      const glm::dvec3 u = p[a] - p[c], w = p[b] - p[c];
      const double weight = std::max(0.0, 0.5 * glm::dot(u, w) / glm::length(glm::cross(u, w)));
      const Eigen::Index ia = unknown(tri[a]), ib = unknown(tri[b]);
      if (ia >= 0) entries.emplace_back(ia, ia, weight);
      if (ib >= 0) entries.emplace_back(ib, ib, weight);
      if (ia >= 0 && ib >= 0) {
        entries.emplace_back(ia, ib, -weight);
        entries.emplace_back(ib, ia, -weight);
      }
    }
  }
  const double length = glm::length(normal);
  if (!(length > 0.0)) return false;
  normal /= length;
  for (Eigen::Index i = 0; i < n; ++i) entries.emplace_back(i, i, 1e-12);  // a vertex with no weights stays put
  Eigen::SparseMatrix<double> matrix(n, n);
  matrix.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(matrix);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd u = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !u.allFinite()) return false;
  for (Eigen::Index i = 0; i < n; ++i)
    mesh.positions[span.firstVertex + static_cast<std::size_t>(i)] += inflation * std::sqrt(std::max(u(i), 0.0)) * normal;
  return true;
}

}  // namespace

std::vector<std::vector<uint32_t>> findBoundaryLoops(const std::vector<std::array<uint32_t, 3>>& triangles) {
  std::vector<std::vector<uint32_t>> loops;
  for (BoundaryLoop& loop : boundaryLoopsWithOutside(triangles)) loops.push_back(std::move(loop.vertices));
  return loops;
}

HoleFillingResult fillHoles(TriangleMesh& mesh, const HoleFillingOptions& options) {
  HoleFillingResult result;
  const std::vector<BoundaryLoop> loops = boundaryLoopsWithOutside(mesh.triangles);
  if (loops.empty()) return result;
  const std::size_t firstNewVertex = mesh.positions.size();
  const std::size_t firstNewTriangle = mesh.triangles.size();
  std::unordered_set<uint64_t> meshEdges;
  meshEdges.reserve(mesh.triangles.size() * 2);
  // sigma at hole vertices: the mean length of the mesh edges around them.
  std::vector<uint8_t> onHole(mesh.positions.size(), 0);
  for (const BoundaryLoop& loop : loops)
    for (uint32_t v : loop.vertices) onHole[v] = 1;
  std::vector<double> sigma(mesh.positions.size(), 0.0), uses(mesh.positions.size(), 0.0);
  for (const Triangle& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = t[c], b = t[(c + 1) % 3];
      meshEdges.insert(undirectedEdgeKey(a, b));
      if (!onHole[a] && !onHole[b]) continue;
      const double length = glm::length(mesh.positions[a] - mesh.positions[b]);
      for (uint32_t v : {a, b}) {
        sigma[v] += onHole[v] ? length : 0.0;
        uses[v] += onHole[v] ? 1.0 : 0.0;
      }
    }
  for (std::size_t v = 0; v < sigma.size(); ++v)
    if (uses[v] > 0.0) sigma[v] /= uses[v];

  std::vector<PatchSpan> spans;
  for (const BoundaryLoop& loop : loops) {
    const std::size_t firstTriangle = mesh.triangles.size(), firstVertex = mesh.positions.size();
    // The dynamic programme needs n^2 memory and n^3 time; past this a scan is missing a
    // whole side, which no automatic patch restores faithfully.
    constexpr std::size_t maxHoleEdges = 2000;
    if (loop.vertices.size() > maxHoleEdges)
      throw InputError("has a hole of " + std::to_string(loop.vertices.size()) + " edges near " +
                       mesh_checks::formatPoint(mesh.positions[loop.vertices.front()]) + ", more than the " +
                       std::to_string(maxHoleEdges) + " that --fill-holes closes; close it in a modelling tool");
    std::vector<Triangle> patch = triangulateHole(mesh.positions, loop, meshEdges);
    if (patch.empty()) {
      const glm::dvec3& p = mesh.positions[loop.vertices.front()];
      throw InputError("has a hole of " + std::to_string(loop.vertices.size()) + " edges near " +
                       mesh_checks::formatPoint(p) +
                       " that cannot be closed without repeating an existing edge; close it in a modelling tool");
    }
    if (options.refine) refinePatch(mesh.positions, sigma, patch, meshEdges, options);
    for (const Triangle& t : patch)
      for (int c = 0; c < 3; ++c) meshEdges.insert(undirectedEdgeKey(t[c], t[(c + 1) % 3]));
    mesh.triangles.insert(mesh.triangles.end(), patch.begin(), patch.end());
    spans.push_back({firstTriangle, mesh.triangles.size(), firstVertex, mesh.positions.size(), &loop});
    ++result.holesFilled;
  }
  if (options.fair) fairNewVertices(mesh, firstNewVertex);
  if (options.inflation > 0.0 && mesh.positions.size() > firstNewVertex) {
    const SurfaceQuery original(
        TriangleMesh{mesh.positions, {mesh.triangles.begin(), mesh.triangles.begin() + static_cast<std::ptrdiff_t>(firstNewTriangle)}},
        BvhQuality::quick);
    for (const PatchSpan& span : spans)
      if (liesOnMesh(mesh, original, span, options) && inflatePatch(mesh, span, options.inflation))
        ++result.holesInflated;
  }
  result.trianglesAdded = mesh.triangles.size() - firstNewTriangle;
  result.verticesAdded = mesh.positions.size() - firstNewVertex;
  return result;
}

}  // namespace cubist
