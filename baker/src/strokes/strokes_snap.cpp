// Snapping stroke points onto a surface and joining them by shortest paths (see strokes.h).
#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "cubist/baker/strokes/strokes.h"
#include "cubist/baker/common/edge_key.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {


// A triangle mesh into which points can be inserted as vertices. Keeps, per triangle of the
// mesh it started from, the triangles that replaced it, so a closest-point hit on the original
// mesh locates the point among few candidates.
class InsertableMesh {
public:
  explicit InsertableMesh(const TriangleMesh& mesh) : mesh_(mesh), children_(mesh.triangles.size()) {
    origin_.resize(mesh.triangles.size());
    halfEdges_.reserve(3 * mesh.triangles.size());
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      origin_[t] = t;
      children_[t] = {t};
      const auto& f = mesh.triangles[t];
      for (int e = 0; e < 3; ++e) {
        const bool fresh = halfEdges_.emplace(detail::directedEdgeKey(f[e], f[(e + 1) % 3]), t).second;
        CUBIST_ASSERT(fresh, "stroke surface is not edge-manifold (the loaders check this)");
      }
    }
  }

  // Inserts point p lying on original triangle `triangle`; returns its vertex. A point within a
  // tiny fraction of an existing vertex or edge reuses it / splits the edge, so that no
  // sliver triangles appear.
  uint32_t insert(uint32_t triangle, const glm::dvec3& p) {
    constexpr double kEps = 1e-6;
    uint32_t best = children_[triangle].front();
    glm::dvec3 w(1.0, 0.0, 0.0);
    double bestDistance = std::numeric_limits<double>::infinity();
    for (uint32_t t : children_[triangle]) {
      const auto& f = mesh_.triangles[t];
      const glm::dvec3 wt = closestPointBarycentric(p, pos(f[0]), pos(f[1]), pos(f[2]));
      const double d = glm::length(wt.x * pos(f[0]) + wt.y * pos(f[1]) + wt.z * pos(f[2]) - p);
      if (d < bestDistance) bestDistance = d, best = t, w = wt;
    }
    const auto f = mesh_.triangles[best];
    for (int k = 0; k < 3; ++k)
      if (w[k] > 1.0 - kEps) return f[k];
    for (int k = 0; k < 3; ++k) {
      if (w[k] >= kEps) continue;
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double s = w[i] + w[j];
      return splitEdge(f[i], f[j], (w[i] * pos(f[i]) + w[j] * pos(f[j])) / s);
    }
    return splitTriangle(best, w.x * pos(f[0]) + w.y * pos(f[1]) + w.z * pos(f[2]));
  }

  const TriangleMesh& mesh() const { return mesh_; }

private:
  const glm::dvec3& pos(uint32_t v) const { return mesh_.positions[v]; }

  uint32_t addVertex(const glm::dvec3& p) {
    mesh_.positions.push_back(p);
    return static_cast<uint32_t>(mesh_.positions.size() - 1);
  }

  void setTriangle(uint32_t t, std::array<uint32_t, 3> f) {
    mesh_.triangles[t] = f;
    for (int e = 0; e < 3; ++e) halfEdges_[detail::directedEdgeKey(f[e], f[(e + 1) % 3])] = t;
  }

  uint32_t addTriangle(uint32_t originalOf, std::array<uint32_t, 3> f) {
    const auto t = static_cast<uint32_t>(mesh_.triangles.size());
    mesh_.triangles.push_back(f);
    origin_.push_back(origin_[originalOf]);
    children_[origin_[originalOf]].push_back(t);
    setTriangle(t, f);
    return t;
  }

  uint32_t splitTriangle(uint32_t t, const glm::dvec3& p) {
    const auto [a, b, c] = mesh_.triangles[t];
    const uint32_t m = addVertex(p);
    setTriangle(t, {a, b, m});
    addTriangle(t, {b, c, m});
    addTriangle(t, {c, a, m});
    return m;
  }

  // Splits edge (u, v) at p in both triangles that share it.
  uint32_t splitEdge(uint32_t u, uint32_t v, const glm::dvec3& p) {
    const uint32_t m = addVertex(p);
    for (auto [from, to] : {std::pair{u, v}, std::pair{v, u}}) {
      const auto it = halfEdges_.find(detail::directedEdgeKey(from, to));
      if (it == halfEdges_.end()) continue;  // a boundary edge: only one side exists
      const uint32_t t = it->second;
      halfEdges_.erase(it);
      const auto& f = mesh_.triangles[t];
      int e = 0;
      while (f[e] != from) ++e;
      const uint32_t x = f[(e + 2) % 3];
      setTriangle(t, {from, m, x});
      addTriangle(t, {m, to, x});
    }
    return m;
  }

  TriangleMesh mesh_;
  std::vector<uint32_t> origin_;                  // per current triangle: the original one
  std::vector<std::vector<uint32_t>> children_;   // per original triangle: current ones
  std::unordered_map<uint64_t, uint32_t> halfEdges_;
};

// Vertex-edge graph in compressed rows, with Euclidean edge lengths.
struct EdgeGraph {
  std::vector<uint32_t> start, neighbour;
  std::vector<double> length;
};

EdgeGraph buildGraph(const TriangleMesh& m) {
  std::vector<std::vector<uint32_t>> adjacency(m.positions.size());
  for (const auto& f : m.triangles)
    for (int e = 0; e < 3; ++e) {
      adjacency[f[e]].push_back(f[(e + 1) % 3]);
      adjacency[f[(e + 1) % 3]].push_back(f[e]);
    }
  EdgeGraph g;
  g.start.push_back(0);
  for (uint32_t v = 0; v < adjacency.size(); ++v) {
    auto& a = adjacency[v];
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    for (uint32_t n : a) {
      g.neighbour.push_back(n);
      g.length.push_back(glm::length(m.positions[n] - m.positions[v]));
    }
    g.start.push_back(static_cast<uint32_t>(g.neighbour.size()));
  }
  return g;
}

// Shortest path from s to t as vertices s..t; empty if t cannot be reached.
std::vector<uint32_t> shortestPath(const EdgeGraph& g, uint32_t s, uint32_t t) {
  const std::size_t n = g.start.size() - 1;
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> previous(n, UINT32_MAX);
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[s] = 0.0;
  queue.push({0.0, s});
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (v == t) break;
    if (d > dist[v]) continue;
    for (uint32_t i = g.start[v]; i < g.start[v + 1]; ++i) {
      const uint32_t w = g.neighbour[i];
      if (d + g.length[i] < dist[w]) {
        dist[w] = d + g.length[i];
        previous[w] = v;
        queue.push({dist[w], w});
      }
    }
  }
  if (s != t && previous[t] == UINT32_MAX) return {};
  std::vector<uint32_t> path{t};
  while (path.back() != s) path.push_back(previous[path.back()]);
  std::reverse(path.begin(), path.end());
  return path;
}

// Appends v to a path, undoing a step instead when v walks straight back (a spur).
void appendVertex(std::vector<uint32_t>& path, uint32_t v) {
  if (!path.empty() && path.back() == v) return;
  if (path.size() >= 2 && path[path.size() - 2] == v) {
    path.pop_back();
    return;
  }
  path.push_back(v);
}

std::string formatDistance(double d) {
  std::ostringstream out;
  out.precision(4);
  out << d;
  return out.str();
}

}  // namespace

TriangleMesh refineTriangles(const TriangleMesh& mesh, int n) {
  CUBIST_ASSERT(n >= 1, "refinement must be at least 1");
  if (n == 1) return mesh;
  TriangleMesh out;
  out.positions = mesh.positions;
  // Per undirected edge, the first of its n-1 interior vertices, ordered from the lower index.
  std::unordered_map<uint64_t, uint32_t> edgeVertices;
  auto edgeVertex = [&](uint32_t a, uint32_t b, int step) {  // step-th of n-1 from a toward b
    const uint32_t lo = std::min(a, b), hi = std::max(a, b);
    const auto [it, inserted] = edgeVertices.try_emplace(detail::undirectedEdgeKey(a, b), static_cast<uint32_t>(out.positions.size()));
    if (inserted)
      for (int i = 1; i < n; ++i)
        out.positions.push_back(out.positions[lo] + (out.positions[hi] - out.positions[lo]) * (double(i) / n));
    return it->second + static_cast<uint32_t>((a == lo ? step : n - step) - 1);
  };
  std::vector<uint32_t> grid;  // (i, j) with i + j <= n at row-major index
  for (const auto& f : mesh.triangles) {
    const glm::dvec3 a = mesh.positions[f[0]], b = mesh.positions[f[1]], c = mesh.positions[f[2]];
    grid.assign(static_cast<std::size_t>((n + 1) * (n + 1)), UINT32_MAX);
    auto at = [&](int i, int j) -> uint32_t& { return grid[static_cast<std::size_t>(j * (n + 1) + i)]; };
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i + j <= n; ++i) {
        if (i == 0 && j == 0) at(i, j) = f[0];
        else if (i == n) at(i, j) = f[1];
        else if (j == n) at(i, j) = f[2];
        else if (j == 0) at(i, j) = edgeVertex(f[0], f[1], i);
        else if (i == 0) at(i, j) = edgeVertex(f[0], f[2], j);
        else if (i + j == n) at(i, j) = edgeVertex(f[1], f[2], j);
        else {
          at(i, j) = static_cast<uint32_t>(out.positions.size());
          out.positions.push_back(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
        }
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        out.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j < n - 1) out.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return out;
}

TracedStrokes traceStrokes(const TriangleMesh& surface, const StrokeSideInput& in, const std::string& source) {
  CUBIST_ASSERT(in.strokes.size() == in.closed.size() && in.strokes.size() == in.labels.size(),
                "stroke side input sizes differ");
  const SurfaceQuery query(surface);
  InsertableMesh insertable(surface);
  auto snap = [&](const glm::dvec3& p, const std::string& what) {
    const SurfacePoint hit = *query.closestPoint(p);
    if (hit.distance > in.tolerance)
      throw InputError(source + ": " + what + " is " + formatDistance(hit.distance) + " from the " + in.side +
                       " surface, farther than the snap tolerance " + formatDistance(in.tolerance) +
                       "; move the point onto the surface or raise --snap-tolerance");
    return hit;
  };

  TracedStrokes out;
  for (std::size_t c = 0; c < in.controlPoints.size(); ++c)
    out.controlPoints.push_back(snap(in.controlPoints[c], "control point " + std::to_string(c) + " on the " + in.side).point);

  // Insert every point first, then search paths on the final mesh.
  std::vector<std::vector<uint32_t>> snapped(in.strokes.size());
  for (std::size_t s = 0; s < in.strokes.size(); ++s)
    for (std::size_t i = 0; i < in.strokes[s].size(); ++i) {
      const SurfacePoint hit = snap(in.strokes[s][i], in.labels[s] + " " + in.side + " point " + std::to_string(i));
      snapped[s].push_back(insertable.insert(hit.triangle, hit.point));
    }
  out.mesh = insertable.mesh();
  const EdgeGraph graph = buildGraph(out.mesh);

  for (std::size_t s = 0; s < in.strokes.size(); ++s) {
    const std::vector<uint32_t>& points = snapped[s];
    std::vector<uint32_t> path{points.front()};
    const std::size_t legs = in.closed[s] ? points.size() : points.size() - 1;
    for (std::size_t i = 0; i < legs; ++i) {
      const uint32_t from = points[i], to = points[(i + 1) % points.size()];
      const std::vector<uint32_t> leg = shortestPath(graph, from, to);
      if (leg.empty())
        throw InputError(source + ": " + in.labels[s] + " " + in.side + " points " + std::to_string(i) + " and " +
                         std::to_string((i + 1) % points.size()) + " lie on separate pieces of the " + in.side +
                         "; put the whole stroke on one piece");
      for (std::size_t k = 1; k < leg.size(); ++k) appendVertex(path, leg[k]);
    }
    if (in.closed[s]) {
      // The loop came back to its start: drop the repeat, then spurs through the start.
      if (path.size() > 1 && path.back() == path.front()) path.pop_back();
      while (path.size() >= 3 && path[1] == path.back()) {
        path.erase(path.begin());
        path.pop_back();
      }
    }
    if (path.size() < (in.closed[s] ? 3u : 2u))
      throw InputError(source + ": " + in.labels[s] + " collapses to " + (path.size() < 2 ? "a point" : "a single edge") +
                       " on the " + in.side + "; spread its points apart");
    out.paths.push_back(std::move(path));
  }
  return out;
}

}  // namespace cubist
