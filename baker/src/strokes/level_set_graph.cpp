// The sampled Reeb graph of a field's level sets (see tunnel_loops.h).
#include <algorithm>

#include <glm/geometric.hpp>

#include "cubist/baker/common/surface_graph.h"
#include "cubist/baker/strokes/tunnel_loops.h"
#include "cubist/engine/error.h"
#include "cubist/baker/common/union_find.h"

namespace cubist {
namespace {

// K levels at the quantiles of f over the vertices, halfway between neighbouring values, so
// that levels are dense where most of the surface is (a point-source field is steep only
// near its sources) and no level equals a vertex's value unless two vertices tie.
std::vector<double> quantileLevels(const std::vector<double>& field, int count) {
  std::vector<double> sorted = field;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> levels;
  const std::size_t n = sorted.size();
  for (int k = 0; k < count; ++k) {
    const std::size_t i = std::min(n - 2, std::size_t((double(k) + 0.5) / double(count) * double(n - 1)));
    const double level = 0.5 * (sorted[i] + sorted[i + 1]);
    if (levels.empty() || level > levels.back()) levels.push_back(level);
  }
  return levels;
}

// Dense ids for a sparse set of indices, reset in O(set size).
class LocalIds {
public:
  explicit LocalIds(std::size_t universe) : id_(universe, kNone) {}
  uint32_t get(uint32_t x) const { return id_[x]; }
  uint32_t add(uint32_t x) {
    if (id_[x] == kNone) {
      id_[x] = uint32_t(members_.size());
      members_.push_back(x);
    }
    return id_[x];
  }
  void clear() {
    for (uint32_t x : members_) id_[x] = kNone;
    members_.clear();
  }
  std::size_t size() const { return members_.size(); }

private:
  std::vector<uint32_t> id_;
  std::vector<uint32_t> members_;
};

}  // namespace

// Builds the graph level by level: a level's contours are nodes, and so are the pieces of
// surface between it and the level above, each linked to the contours it touches.
class LevelSetGraph::Builder {
public:
  Builder(const TriangleMesh& mesh, const std::vector<double>& field, const std::vector<double>& levels,
          const SurfaceGraph& graph, std::vector<Node>& nodes)
      : mesh_(mesh), field_(field), levels_(levels), graph_(graph), nodes_(nodes),
        bandVertices_(mesh.positions.size()) {}

  // Every level and band into the nodes; the number of links between them.
  std::size_t build() {
    LocalIds lowerIds(graph_.edgeCount()), upperIds(graph_.edgeCount());
    std::vector<uint32_t> lowerNode, upperNode;
    buildLevel(0, lowerIds, lowerNode);
    for (std::size_t k = 0; k + 1 < levels_.size(); ++k) {
      buildLevel(k + 1, upperIds, upperNode);
      buildBand(k, lowerIds, lowerNode, upperIds, upperNode);
      std::swap(lowerIds, upperIds);
      std::swap(lowerNode, upperNode);
    }
    return edgesOfGraph_;
  }

  // Independent cycles: E - V + (connected components).
  static int independentCycles(const std::vector<Node>& nodes, std::size_t edges) {
    detail::UnionFind components(nodes.size());
    for (uint32_t a = 0; a < nodes.size(); ++a)
      for (uint32_t b : nodes[a].neighbours) components.unite(a, b);
    std::size_t componentCount = 0;
    for (uint32_t a = 0; a < nodes.size(); ++a) componentCount += components.find(a) == a ? 1 : 0;
    return int(edges) - int(nodes.size()) + int(componentCount);
  }

private:
  bool below(uint32_t v, std::size_t k) const { return field_[v] < levels_[k]; }
  bool crosses(uint32_t e, std::size_t k) const {
    return below(graph_.edges()[e][0], k) != below(graph_.edges()[e][1], k);
  }

  // Contours of one level: the crossed edges, joined through the triangles they share.
  void buildLevel(std::size_t k, LocalIds& ids, std::vector<uint32_t>& contourOfLocal) {
    ids.clear();
    for (uint32_t e = 0; e < graph_.edgeCount(); ++e)
      if (crosses(e, k)) ids.add(e);
    detail::UnionFind pieces(ids.size());
    for (uint32_t t = 0; t < mesh_.triangles.size(); ++t) {
      uint32_t first = kNone;
      for (int c = 0; c < 3; ++c) {
        const uint32_t local = ids.get(graph_.triangleEdge(t, c));
        if (local == kNone) continue;
        if (first == kNone) first = local;
        else pieces.unite(first, local);
      }
    }
    std::vector<uint32_t> nodeOfRoot(ids.size(), kNone);
    contourOfLocal.assign(ids.size(), kNone);
    for (uint32_t local = 0; local < ids.size(); ++local) {
      uint32_t& node = nodeOfRoot[pieces.find(local)];
      if (node == kNone) {
        node = uint32_t(nodes_.size());
        nodes_.push_back({true, int(k), {}, {}});
      }
      contourOfLocal[local] = node;
    }
    for (uint32_t e = 0; e < graph_.edgeCount(); ++e)
      if (const uint32_t local = ids.get(e); local != kNone) nodes_[contourOfLocal[local]].crossingEdges.push_back(e);
  }

  // The pieces of surface between levels k and k + 1: every triangle that reaches into the
  // band joins the band's elements it touches (its vertices inside, its edges crossing
  // either level), since a triangle's part of the band is convex.
  void buildBand(std::size_t k, const LocalIds& lower, const std::vector<uint32_t>& lowerNode, const LocalIds& upper,
                 const std::vector<uint32_t>& upperNode) {
    bandVertices_.clear();
    for (uint32_t v = 0; v < mesh_.positions.size(); ++v)
      if (!below(v, k) && below(v, k + 1)) bandVertices_.add(v);
    const uint32_t upperBase = uint32_t(lower.size()), vertexBase = uint32_t(lower.size() + upper.size());
    detail::UnionFind band(lower.size() + upper.size() + bandVertices_.size());
    for (uint32_t t = 0; t < mesh_.triangles.size(); ++t) {
      uint32_t first = kNone;
      const auto join = [&](uint32_t element) {
        if (first == kNone) first = element;
        else band.unite(first, element);
      };
      for (int c = 0; c < 3; ++c) {
        const uint32_t e = graph_.triangleEdge(t, c);
        if (const uint32_t l = lower.get(e); l != kNone) join(l);
        if (const uint32_t u = upper.get(e); u != kNone) join(upperBase + u);
        if (const uint32_t v = bandVertices_.get(mesh_.triangles[t][c]); v != kNone) join(vertexBase + v);
      }
    }
    std::vector<uint32_t> nodeOfRoot(lower.size() + upper.size() + bandVertices_.size(), kNone);
    const auto link = [&](uint32_t element, uint32_t contourNode) {
      uint32_t& node = nodeOfRoot[band.find(element)];
      if (node == kNone) {
        node = uint32_t(nodes_.size());
        nodes_.push_back({false, int(k), {}, {}});
      }
      std::vector<uint32_t>& around = nodes_[node].neighbours;
      if (std::find(around.begin(), around.end(), contourNode) != around.end()) return;
      around.push_back(contourNode);
      nodes_[contourNode].neighbours.push_back(node);
      ++edgesOfGraph_;
    };
    for (uint32_t l = 0; l < lower.size(); ++l) link(l, lowerNode[l]);
    for (uint32_t u = 0; u < upper.size(); ++u) link(upperBase + u, upperNode[u]);
  }

  const TriangleMesh& mesh_;
  const std::vector<double>& field_;
  const std::vector<double>& levels_;
  const SurfaceGraph& graph_;
  std::vector<Node>& nodes_;
  LocalIds bandVertices_;
  std::size_t edgesOfGraph_ = 0;
};

LevelSetGraph::LevelSetGraph(const TriangleMesh& mesh, const std::vector<double>& field, int levelCount)
    : mesh_(mesh), field_(field), graph_(std::make_shared<SurfaceGraph>(mesh)),
      levels_(quantileLevels(field, levelCount)) {
  const std::size_t links = Builder(mesh, field_, levels_, *graph_, nodes_).build();
  removed_.assign(nodes_.size(), false);
  cycles_ = Builder::independentCycles(nodes_, links);
}

double LevelSetGraph::level(uint32_t node) const { return levels_[std::size_t(nodes_[node].levelIndex)]; }

bool LevelSetGraph::connectedWithout(uint32_t node) const {
  std::vector<bool> seen(nodes_.size(), false);
  std::size_t alive = 0;
  uint32_t start = kNone;
  for (uint32_t a = 0; a < nodes_.size(); ++a)
    if (!removed_[a] && a != node) {
      ++alive;
      if (start == kNone) start = a;
    }
  if (start == kNone) return true;
  std::vector<uint32_t> stack{start};
  seen[start] = true;
  std::size_t reached = 0;
  while (!stack.empty()) {
    const uint32_t a = stack.back();
    stack.pop_back();
    ++reached;
    for (uint32_t b : nodes_[a].neighbours)
      if (!seen[b] && !removed_[b] && b != node) {
        seen[b] = true;
        stack.push_back(b);
      }
  }
  return reached == alive;
}

std::vector<std::vector<uint32_t>> LevelSetGraph::cuttableChains() const {
  // Contours joined by a piece with exactly one contour below and one above are one chain.
  detail::UnionFind chains(nodes_.size());
  for (uint32_t a = 0; a < nodes_.size(); ++a) {
    const Node& band = nodes_[a];
    if (band.contour || removed_[a] || band.neighbours.size() != 2) continue;
    const uint32_t x = band.neighbours[0], y = band.neighbours[1];
    if (removed_[x] || removed_[y] || nodes_[x].levelIndex == nodes_[y].levelIndex) continue;
    chains.unite(x, y);
  }
  std::vector<std::vector<uint32_t>> byRoot(nodes_.size());
  for (uint32_t a = 0; a < nodes_.size(); ++a)
    if (nodes_[a].contour && !removed_[a]) byRoot[chains.find(a)].push_back(a);
  std::vector<std::vector<uint32_t>> result;
  for (std::vector<uint32_t>& chain : byRoot) {
    if (chain.empty()) continue;
    std::sort(chain.begin(), chain.end(),
              [&](uint32_t a, uint32_t b) { return nodes_[a].levelIndex < nodes_[b].levelIndex; });
    // A contour at the first or last level bounds a cap: cutting there splits off a disc.
    const uint32_t middle = chain[chain.size() / 2];
    if (nodes_[middle].neighbours.size() == 2 && connectedWithout(middle)) result.push_back(std::move(chain));
  }
  return result;
}

void LevelSetGraph::cut(uint32_t node) {
  CUBIST_ASSERT(nodes_[node].contour && !removed_[node], "only a contour still in the graph can be cut");
  removed_[node] = true;
  --cycles_;
}

LevelContour LevelSetGraph::contour(uint32_t node) const {
  const SurfaceGraph& graph = *graph_;
  const Node& n = nodes_[node];
  const double c = levels_[std::size_t(n.levelIndex)];
  const auto below = [&](uint32_t v) { return field_[v] < c; };
  // In a counter-clockwise triangle the contour runs from the edge where f falls (walking the
  // triangle's boundary) to the edge where it rises, which puts higher f on its left.
  const auto localOf = [&](uint32_t e) {  // crossingEdges is sorted
    return uint32_t(std::lower_bound(n.crossingEdges.begin(), n.crossingEdges.end(), e) - n.crossingEdges.begin());
  };
  std::vector<uint32_t> next(n.crossingEdges.size(), kNone);
  for (uint32_t e : n.crossingEdges)
    for (uint32_t t : graph.edgeTriangles(e)) {
      CUBIST_ASSERT(t != kNone, "level-set contours need a closed mesh");
      uint32_t falling = kNone, rising = kNone;
      for (int c0 = 0; c0 < 3; ++c0) {
        const uint32_t a = mesh_.triangles[t][(c0 + 1) % 3], b = mesh_.triangles[t][(c0 + 2) % 3];
        if (below(a) == below(b)) continue;
        (below(a) ? rising : falling) = graph.triangleEdge(t, c0);
      }
      CUBIST_ASSERT(falling != kNone && rising != kNone, "a crossed triangle has one falling and one rising edge");
      if (falling == e) next[localOf(e)] = localOf(rising);
    }
  LevelContour result;
  result.level = c;
  uint32_t at = 0;
  for (std::size_t i = 0; i < next.size(); ++i) {
    const auto [a, b] = graph.edges()[n.crossingEdges[at]];
    const double t = (c - field_[a]) / (field_[b] - field_[a]);
    result.points.push_back(mesh_.positions[a] + t * (mesh_.positions[b] - mesh_.positions[a]));
    at = next[at];
    CUBIST_ASSERT(at != kNone, "a level-set contour is not closed");
    if (at == 0 && i + 1 < next.size()) CUBIST_ASSERT(false, "a level-set contour is not one loop");
  }
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const glm::dvec3& p = result.points[i];
    const glm::dvec3& q = result.points[(i + 1) % result.points.size()];
    const double l = glm::length(q - p);
    result.length += l;
    result.centroid += 0.5 * l * (p + q);
  }
  if (result.length > 0.0) result.centroid /= result.length;
  return result;
}


}  // namespace cubist
