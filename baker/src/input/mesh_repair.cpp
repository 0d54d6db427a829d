// `--repair` (mesh_repair.h): collapses and flips for degenerate triangles, duplicate
// removal, non-manifold edges paired by wedge and vertices split by fan, tiny components.
// Like the checks, everything runs on flat arrays with sorting and union-find.
#include "cubist/baker/input/mesh_repair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_set>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cubist/baker/common/edge_key.h"
#include "cubist/baker/common/union_find.h"
#include "cubist/engine/error.h"
#include "cubist/engine/mesh.h"

namespace cubist {

namespace {

using detail::undirectedEdgeKey;
using detail::UnionFind;
using mesh_checks::EdgeUse;
using mesh_checks::sortedEdgeUses;
using mesh_checks::Triangle;
constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

bool repeatsCorner(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[2] == t[0]; }

double area(const std::vector<glm::dvec3>& positions, const Triangle& t) {
  const glm::dvec3& a = positions[t[0]];
  return 0.5 * glm::length(glm::cross(positions[t[1]] - a, positions[t[2]] - a));
}

// Whether triangle t runs its edge a -> b (rather than b -> a).
bool runs(const Triangle& t, uint32_t a, uint32_t b) {
  for (int c = 0; c < 3; ++c)
    if (t[c] == a && t[(c + 1) % 3] == b) return true;
  return false;
}

uint32_t thirdCorner(const Triangle& t, uint32_t a, uint32_t b) {
  for (uint32_t v : t)
    if (v != a && v != b) return v;
  return kNone;
}

// Runs of equal keys in sorted edge uses: calls f(first, end) per edge.
template <typename F>
void forEachEdge(const std::vector<EdgeUse>& edges, F&& f) {
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    f(i, j);
    i = j;
  }
}

// One round of needle collapses: the short edge of every needle is welded (to the smaller
// index, keeping its position); triangles that then repeat a corner vanish. Returns the
// number of edges collapsed.
std::size_t collapseNeedles(const std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                            const std::vector<uint32_t>& needles) {
  UnionFind weld(positions.size());
  std::size_t collapsed = 0;
  for (uint32_t f : needles) {
    const Triangle& t = triangles[f];
    int shortest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
      const double length = glm::length(positions[t[(c + 1) % 3]] - positions[t[c]]);
      if (length < best) best = length, shortest = c;
    }
    const uint32_t a = weld.find(t[shortest]), b = weld.find(t[(shortest + 1) % 3]);
    if (a == b) continue;  // an earlier weld of this round already joined them
    if (a < b) weld.unite(b, a);
    else weld.unite(a, b);
    ++collapsed;
  }
  for (Triangle& t : triangles)
    for (uint32_t& v : t) v = weld.find(v);
  std::erase_if(triangles, repeatsCorner);
  return collapsed;
}

// One round of cap flips: the longest edge a -> b of a cap (a, b, c) and the neighbour
// (b, a, d) across it become (a, d, c) and (d, b, c). Skipped where the edge does not have
// exactly those two triangles, where the two disagree in orientation, where c-d is already
// an edge, or where a triangle was flipped earlier in the round.
std::size_t flipCaps(const std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                     const std::vector<uint32_t>& caps) {
  const std::vector<EdgeUse> edges = sortedEdgeUses(triangles);
  std::unordered_set<uint64_t> edgeSet;
  edgeSet.reserve(edges.size());
  for (const EdgeUse& e : edges) edgeSet.insert(e.key);
  std::vector<uint8_t> touched(triangles.size(), 0);
  std::size_t flipped = 0;
  for (uint32_t f : caps) {
    if (touched[f]) continue;
    const Triangle t = triangles[f];
    int longest = 0;
    double best = -1.0;
    for (int c = 0; c < 3; ++c) {
      const double length = glm::length(positions[t[(c + 1) % 3]] - positions[t[c]]);
      if (length > best) best = length, longest = c;
    }
    const uint32_t a = t[longest], b = t[(longest + 1) % 3], c = t[(longest + 2) % 3];
    const uint64_t key = undirectedEdgeKey(a, b);
    const auto first = std::lower_bound(edges.begin(), edges.end(), key,
                                        [](const EdgeUse& e, uint64_t k) { return e.key < k; });
    if (first + 1 >= edges.end() || (first + 1)->key != key || (first + 2 < edges.end() && (first + 2)->key == key))
      continue;  // a boundary or non-manifold edge: nothing to flip with
    const uint32_t g = first->face == f ? (first + 1)->face : first->face;
    if (touched[g] || !runs(triangles[g], b, a)) continue;
    const uint32_t d = thirdCorner(triangles[g], a, b);
    if (d == c || edgeSet.count(undirectedEdgeKey(c, d))) continue;
    triangles[f] = {a, d, c};
    triangles[g] = {d, b, c};
    edgeSet.insert(undirectedEdgeKey(c, d));
    touched[f] = touched[g] = 1;
    ++flipped;
  }
  return flipped;
}

// The pairing of the triangles around one edge a -> b (a < b) into wedges of the solid.
// Sorted by the angle of their third corner about the axis, a triangle running b -> a has
// its solid side towards increasing angle and one running a -> b towards decreasing angle;
// so a triangle running b -> a and the next one counter-clockwise running a -> b bound one
// wedge. Those are paired first (repeatedly, as pairs leave the ring); what is left (faces
// of inconsistent orientation) is paired with its neighbour in angle, and an odd one out
// stays unpaired. Returns pairs as indices into `uses`.
void pairAroundEdge(const std::vector<glm::dvec3>& positions, const std::vector<Triangle>& triangles,
                    const EdgeUse* uses, std::size_t count, std::vector<std::pair<uint32_t, uint32_t>>& pairs,
                    std::vector<uint32_t>& unpaired) {
  const uint32_t a = static_cast<uint32_t>(uses[0].key >> 32), b = static_cast<uint32_t>(uses[0].key);
  const glm::dvec3 origin = positions[a];
  glm::dvec3 axis = positions[b] - origin;
  axis /= std::max(glm::length(axis), std::numeric_limits<double>::min());
  struct Around {
    double angle;
    bool backward;  // runs b -> a
    uint32_t use;
  };
  std::vector<Around> ring;
  glm::dvec3 u(0.0), w(0.0);
  for (std::size_t k = 0; k < count; ++k) {
    const Triangle& t = triangles[uses[k].face];
    const glm::dvec3 offset = positions[thirdCorner(t, a, b)] - origin;
    const glm::dvec3 d = offset - axis * glm::dot(offset, axis);
    if (k == 0) {
      u = d / std::max(glm::length(d), std::numeric_limits<double>::min());
      w = glm::cross(axis, u);
    }
    ring.push_back({std::atan2(glm::dot(d, w), glm::dot(d, u)), runs(t, b, a), static_cast<uint32_t>(k)});
  }
  std::stable_sort(ring.begin(), ring.end(), [](const Around& x, const Around& y) { return x.angle < y.angle; });
  for (bool progress = true; progress && ring.size() >= 2;) {
    progress = false;
    for (std::size_t i = 0; i < ring.size() && ring.size() >= 2; ++i) {
      const std::size_t j = (i + 1) % ring.size();
      if (!ring[i].backward || ring[j].backward) continue;
      pairs.push_back({ring[i].use, ring[j].use});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(std::max(i, j)));
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(std::min(i, j)));
      progress = true;
      break;
    }
  }
  std::size_t i = 0;
  for (; i + 1 < ring.size(); i += 2) pairs.push_back({ring[i].use, ring[i + 1].use});
  if (i < ring.size()) unpaired.push_back(ring[i].use);
}

uint32_t cornerOf(const Triangle& t, uint32_t v) { return t[0] == v ? 0u : (t[1] == v ? 1u : 2u); }

}  // namespace

std::size_t MeshRepairReport::changes() const {
  return needlesCollapsed + capsFlipped + duplicateFacesRemoved + nonManifoldEdges + unpairedFacesRemoved +
         nonManifoldVertices + tinyComponentsRemoved;
}

std::string describeRepair(const MeshRepairReport& r) {
  std::string text;
  auto add = [&](std::size_t n, const char* one, const char* many) {
    if (n == 0) return;
    text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + (n == 1 ? one : many);
  };
  add(r.needlesCollapsed, "needle edge collapsed", "needle edges collapsed");
  add(r.capsFlipped, "cap edge flipped", "cap edges flipped");
  add(r.duplicateFacesRemoved, "duplicate face removed", "duplicate faces removed");
  add(r.nonManifoldEdges, "non-manifold edge split", "non-manifold edges split");
  add(r.unpairedFacesRemoved, "unpaired face on such an edge removed", "unpaired faces on such edges removed");
  add(r.nonManifoldVertices, "non-manifold vertex split", "non-manifold vertices split");
  if (r.tinyComponentsRemoved > 0)
    text += (text.empty() ? "" : ", ") + std::to_string(r.tinyComponentsRemoved) +
            (r.tinyComponentsRemoved == 1 ? " tiny component (" : " tiny components (") +
            std::to_string(r.tinyComponentTrianglesRemoved) + " triangles) removed";
  return text.empty() ? "nothing changed" : text;
}

void to_json(nlohmann::json& j, const MeshRepairReport& r) {
  j = {{"needles_collapsed", r.needlesCollapsed},
       {"caps_flipped", r.capsFlipped},
       {"duplicate_faces_removed", r.duplicateFacesRemoved},
       {"non_manifold_edges", r.nonManifoldEdges},
       {"unpaired_faces_removed", r.unpairedFacesRemoved},
       {"non_manifold_vertices", r.nonManifoldVertices},
       {"vertices_added", r.verticesAdded},
       {"tiny_components_removed", r.tinyComponentsRemoved},
       {"tiny_component_triangles_removed", r.tinyComponentTrianglesRemoved}};
}

void repairDegenerateAndDuplicateFaces(const std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                                       const MeshRepairOptions& options, MeshRepairReport& report) {
  const double diagonal = boundingBox(positions).diagonal();
  const double minArea = options.degenerateRelativeArea * diagonal * diagonal;
  const double collapseLength = options.collapseRelativeLength * diagonal;

  // 1. Degenerate triangles with three distinct corners (repeated corners the loader drops).
  for (int pass = 0; pass < options.maxDegeneratePasses; ++pass) {
    std::vector<uint32_t> needles, caps;
    for (uint32_t f = 0; f < triangles.size(); ++f) {
      const Triangle& t = triangles[f];
      if (repeatsCorner(t) || area(positions, t) > minArea) continue;
      double shortest = std::numeric_limits<double>::infinity();
      for (int c = 0; c < 3; ++c) shortest = std::min(shortest, glm::length(positions[t[(c + 1) % 3]] - positions[t[c]]));
      (shortest <= collapseLength ? needles : caps).push_back(f);
    }
    if (!needles.empty()) {  // collapses first: they change the triangles the caps would flip with
      report.needlesCollapsed += collapseNeedles(positions, triangles, needles);
      continue;
    }
    const std::size_t flipped = caps.empty() ? 0 : flipCaps(positions, triangles, caps);
    report.capsFlipped += flipped;
    if (flipped == 0) break;
  }

  // 2. Duplicates: groups of triangles with the same corners. One copy stays where most of
  // its edges are used an odd number of times by the other triangles (the surface around
  // needs it to close); otherwise the whole group goes.
  std::vector<uint32_t> order(triangles.size());
  std::iota(order.begin(), order.end(), 0u);
  auto sortedCorners = [&](uint32_t f) {
    Triangle t = triangles[f];
    std::sort(t.begin(), t.end());
    return t;
  };
  std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) {
    const Triangle sx = sortedCorners(x), sy = sortedCorners(y);
    return sx < sy || (sx == sy && x < y);
  });
  bool anyDuplicate = false;
  for (std::size_t i = 0; i + 1 < order.size() && !anyDuplicate; ++i)
    anyDuplicate = sortedCorners(order[i]) == sortedCorners(order[i + 1]);
  if (!anyDuplicate) return;
  const std::vector<EdgeUse> edges = sortedEdgeUses(triangles);
  auto usesOf = [&](uint32_t x, uint32_t y) {
    const uint64_t key = undirectedEdgeKey(x, y);
    const auto range = std::equal_range(edges.begin(), edges.end(), EdgeUse{key, 0, 0},
                                        [](const EdgeUse& e, const EdgeUse& o) { return e.key < o.key; });
    return static_cast<std::size_t>(range.second - range.first);
  };
  std::vector<uint8_t> remove(triangles.size(), 0);
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    const Triangle corners = sortedCorners(order[i]);
    while (j < order.size() && sortedCorners(order[j]) == corners) ++j;
    const std::size_t copies = j - i;
    if (copies > 1) {
      int oddEdges = 0;
      for (int c = 0; c < 3; ++c) oddEdges += (usesOf(corners[c], corners[(c + 1) % 3]) - copies) % 2;
      const std::size_t keep = oddEdges >= 2 ? 1 : 0;
      for (std::size_t k = i + keep; k < j; ++k) remove[order[k]] = 1;
      report.duplicateFacesRemoved += copies - keep;
    }
    i = j;
  }
  std::size_t out = 0;
  for (std::size_t f = 0; f < triangles.size(); ++f)
    if (!remove[f]) triangles[out++] = triangles[f];
  triangles.resize(out);
}

namespace {

// The edge uses after the pairing, and the face pairs on non-manifold edges (as their indices).
struct PairedEdges {
  std::vector<EdgeUse> edges;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
};

// 3. Non-manifold edges: pair their triangles; remove the unpaired ones and pair again (a removed
// fin changes the rings of its other edges) until every triangle has a partner.
PairedEdges pairNonManifoldEdges(const std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                                 MeshRepairReport& report) {
  PairedEdges paired;
  std::vector<EdgeUse>& edges = paired.edges;
  std::vector<std::pair<uint32_t, uint32_t>>& pairs = paired.pairs;
  for (int round = 0;; ++round) {
    edges = sortedEdgeUses(triangles);
    pairs.clear();
    std::vector<uint32_t> unpaired;
    std::size_t nonManifold = 0;
    forEachEdge(edges, [&](std::size_t i, std::size_t j) {
      if (j - i <= 2) return;
      ++nonManifold;
      std::vector<std::pair<uint32_t, uint32_t>> local;
      std::vector<uint32_t> lonely;
      pairAroundEdge(positions, triangles, edges.data() + i, j - i, local, lonely);
      for (const auto& [x, y] : local) pairs.push_back({static_cast<uint32_t>(i + x), static_cast<uint32_t>(i + y)});
      for (uint32_t x : lonely) unpaired.push_back(edges[i + x].face);
    });
    if (round == 0) report.nonManifoldEdges = nonManifold;
    if (unpaired.empty()) break;
    CUBIST_ASSERT(round < 64, "non-manifold edge pairing does not settle");
    std::sort(unpaired.begin(), unpaired.end());
    unpaired.erase(std::unique(unpaired.begin(), unpaired.end()), unpaired.end());
    report.unpairedFacesRemoved += unpaired.size();
    std::size_t out = 0;
    for (uint32_t f = 0, next = 0; f < triangles.size(); ++f) {
      if (next < unpaired.size() && unpaired[next] == f) {
        ++next;
        continue;
      }
      triangles[out++] = triangles[f];
    }
    triangles.resize(out);
  }
  return paired;
}

// 4. Fans: corners of one vertex joined across every two-triangle edge and every pair; each group
// beyond the first gets its own copy of the vertex.
void splitFans(const PairedEdges& paired, std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
               std::vector<uint32_t>& inputIndex, MeshRepairReport& report) {
  const std::vector<EdgeUse>& edges = paired.edges;
  UnionFind fans(triangles.size() * 3);
  auto join = [&](const EdgeUse& e, const EdgeUse& o) {
    const uint32_t a = static_cast<uint32_t>(e.key >> 32), b = static_cast<uint32_t>(e.key);
    for (uint32_t v : {a, b})
      fans.unite(e.face * 3 + cornerOf(triangles[e.face], v), o.face * 3 + cornerOf(triangles[o.face], v));
  };
  forEachEdge(edges, [&](std::size_t i, std::size_t j) {
    if (j - i == 2) join(edges[i], edges[i + 1]);
  });
  for (const auto& [x, y] : paired.pairs) join(edges[x], edges[y]);
  std::vector<uint32_t> fanOwner(positions.size(), kNone);  // the fan (corner root) that keeps vertex v
  std::vector<uint32_t> copyOf(triangles.size() * 3, kNone);  // root corner -> its vertex copy
  std::vector<uint8_t> split(positions.size(), 0);
  for (uint32_t corner = 0; corner < triangles.size() * 3; ++corner) {
    uint32_t& v = triangles[corner / 3][corner % 3];
    const uint32_t root = fans.find(corner);
    if (fanOwner[v] == kNone) fanOwner[v] = root;
    if (fanOwner[v] == root) continue;
    if (copyOf[root] == kNone) {
      copyOf[root] = static_cast<uint32_t>(positions.size());
      positions.push_back(positions[v]);
      inputIndex.push_back(inputIndex[v]);
      ++report.verticesAdded;
      if (!split[v]) ++report.nonManifoldVertices;
      split[v] = 1;
    }
    v = copyOf[root];
  }
}

// 5. Tiny components, by faces joined across edges (each has at most two now).
void removeTinyComponents(const MeshRepairOptions& options, std::vector<Triangle>& triangles,
                          MeshRepairReport& report) {
  if (options.tinyComponentFraction <= 0.0 || triangles.empty()) return;
  const std::vector<EdgeUse> edges = sortedEdgeUses(triangles);
  UnionFind pieces(triangles.size());
  forEachEdge(edges, [&](std::size_t i, std::size_t j) {
    CUBIST_ASSERT(j - i <= 2, "an edge kept more than two triangles after the repair");
    if (j - i == 2) pieces.unite(edges[i].face, edges[i + 1].face);
  });
  std::vector<std::size_t> size(triangles.size(), 0);
  for (uint32_t f = 0; f < triangles.size(); ++f) ++size[pieces.find(f)];
  const std::size_t largest = *std::max_element(size.begin(), size.end());
  const double threshold = options.tinyComponentFraction * static_cast<double>(largest);
  std::size_t out = 0;
  for (uint32_t f = 0; f < triangles.size(); ++f) {
    const uint32_t root = pieces.find(f);
    if (static_cast<double>(size[root]) >= threshold) {
      triangles[out++] = triangles[f];
      continue;
    }
    if (root == f) ++report.tinyComponentsRemoved;
    ++report.tinyComponentTrianglesRemoved;
  }
  triangles.resize(out);
}

}  // namespace

void repairNonManifold(std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                       std::vector<uint32_t>& inputIndex, const MeshRepairOptions& options,
                       MeshRepairReport& report) {
  const PairedEdges paired = pairNonManifoldEdges(positions, triangles, report);
  splitFans(paired, positions, triangles, inputIndex, report);
  removeTinyComponents(options, triangles, report);
}

}  // namespace cubist
