// The cleaning steps and checks of the mesh loader (see mesh_checks.h). Everything works
// on flat arrays with sorting and union-find so a 100k-triangle scan takes milliseconds.
#include "cubist/baker/input/mesh_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "cubist/engine/error.h"
#include "cubist/engine/mesh.h"
#include "cubist/baker/common/edge_key.h"

namespace cubist::mesh_checks {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

// Union-find with path halving; corners and faces are merged with it.
struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};

uint32_t cornerOf(const Triangle& t, uint32_t v) {
  return t[0] == v ? 0u : (t[1] == v ? 1u : 2u);
}

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

bool insideTriangle(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return cross2(b - a, p - a) >= 0.0 && cross2(c - b, p - b) >= 0.0 && cross2(a - c, p - c) >= 0.0;
}

// Splits one polygon. Projects it into the plane of its Newell normal (which follows the
// polygon's winding, so the projection is counter-clockwise and the triangles keep the
// polygon's orientation), then fans if it is strictly convex and clips ears otherwise.
void triangulatePolygon(const std::vector<glm::dvec3>& positions, const uint32_t* corners,
                        std::size_t n, std::vector<Triangle>& out) {
  glm::dvec3 normal(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3& a = positions[corners[i]];
    const glm::dvec3& b = positions[corners[(i + 1) % n]];
    normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const double length = glm::length(normal);
  if (!(length > 0.0)) {  // no plane: fan, and let the degenerate check drop what is flat
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({corners[0], corners[i], corners[i + 1]});
    return;
  }
  normal /= length;
  const glm::dvec3 axis = std::abs(normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(normal, axis));
  const glm::dvec3 v = glm::cross(normal, u);
  std::vector<glm::dvec2> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 d = positions[corners[i]] - positions[corners[0]];
    q[i] = {glm::dot(d, u), glm::dot(d, v)};
  }
  auto turn = [&](std::size_t a, std::size_t b, std::size_t c) { return cross2(q[b] - q[a], q[c] - q[b]); };
  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i) convex = turn((i + n - 1) % n, i, (i + 1) % n) > 0.0;
  if (convex) {
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({corners[0], corners[i], corners[i + 1]});
    return;
  }
  std::vector<std::size_t> ring(n);
  std::iota(ring.begin(), ring.end(), std::size_t{0});
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t ear = m;
    for (std::size_t i = 0; i < m && ear == m; ++i) {
      const std::size_t a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
      if (turn(a, b, c) <= 0.0) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const std::size_t p = ring[j];
        if (p == a || p == b || p == c) continue;
        empty = !insideTriangle(q[p], q[a], q[b], q[c]);
      }
      if (empty) ear = i;
    }
    if (ear == m) ear = 0;  // self-intersecting polygon: clip anyway, the checks judge the result
    out.push_back({corners[ring[(ear + m - 1) % m]], corners[ring[ear]], corners[ring[(ear + 1) % m]]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  out.push_back({corners[ring[0]], corners[ring[1]], corners[ring[2]]});
}

}  // namespace

std::string formatPoint(const glm::dvec3& p) {
  char text[128];
  std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", p.x, p.y, p.z);
  return text;
}

std::string MessageContext::vertex(uint32_t v) const {
  const uint32_t original = inputIndex ? (*inputIndex)[v] : v;
  return "vertex " + std::to_string(original) + " at " + formatPoint((*positions)[v]);
}

void MessageContext::fail(const std::string& what) const { throw InputError("mesh '" + file + "' " + what); }

void checkFinite(const MessageContext& where, const std::vector<glm::dvec3>& positions) {
  for (std::size_t v = 0; v < positions.size(); ++v) {
    for (int axis = 0; axis < 3; ++axis) {
      const double value = positions[v][axis];
      if (std::isfinite(value)) continue;
      char text[64];
      std::snprintf(text, sizeof text, "%c = %g", "xyz"[axis], value);
      where.fail("has a non-finite coordinate at vertex " + std::to_string(v) + " (" + text +
                 "); fix or remove that vertex and export again");
    }
  }
}

std::vector<Triangle> triangulatePolygons(const PolygonSoup& soup, std::size_t& polygonsTriangulated) {
  std::vector<Triangle> triangles;
  triangles.reserve(soup.indices.size() / 3 + 1);
  polygonsTriangulated = 0;
  for (std::size_t f = 0; f < soup.faceCount(); ++f) {
    const uint32_t* corners = soup.indices.data() + soup.faceStart[f];
    const std::size_t n = soup.faceStart[f + 1] - soup.faceStart[f];
    if (n < 3) continue;  // readers hand over lines and points as faces at times; nothing to keep
    if (n == 3) {
      triangles.push_back({corners[0], corners[1], corners[2]});
      continue;
    }
    ++polygonsTriangulated;
    triangulatePolygon(soup.positions, corners, n, triangles);
  }
  return triangles;
}

std::size_t dropDegenerateTriangles(const std::vector<glm::dvec3>& positions,
                                    std::vector<Triangle>& triangles, double relativeArea) {
  const double diagonal = boundingBox(positions).diagonal();
  const double minArea = relativeArea * diagonal * diagonal;
  const std::size_t before = triangles.size();
  std::erase_if(triangles, [&](const Triangle& t) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return true;
    const glm::dvec3& a = positions[t[0]];
    const double area = 0.5 * glm::length(glm::cross(positions[t[1]] - a, positions[t[2]] - a));
    return !(area > minArea);
  });
  return before - triangles.size();
}

std::size_t dropUnreferencedVertices(std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                                     std::vector<uint32_t>& inputIndex) {
  std::vector<uint32_t> remap(positions.size(), kNone);
  for (const Triangle& t : triangles)
    for (uint32_t v : t) remap[v] = 0;
  uint32_t next = 0;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (remap[v] == kNone) continue;
    remap[v] = next;
    positions[next] = positions[v];
    inputIndex[next] = inputIndex[v];
    ++next;
  }
  const std::size_t dropped = positions.size() - next;
  positions.resize(next);
  inputIndex.resize(next);
  for (Triangle& t : triangles)
    for (uint32_t& v : t) v = remap[v];
  return dropped;
}

std::vector<EdgeUse> sortedEdgeUses(const std::vector<Triangle>& triangles) {
  std::vector<EdgeUse> uses;
  uses.reserve(triangles.size() * 3);
  for (uint32_t f = 0; f < triangles.size(); ++f)
    for (uint32_t c = 0; c < 3; ++c) uses.push_back({detail::undirectedEdgeKey(triangles[f][c], triangles[f][(c + 1) % 3]), f, c});
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& a, const EdgeUse& b) {
    return a.key < b.key || (a.key == b.key && a.face < b.face);
  });
  return uses;
}

void checkManifold(const MessageContext& where, const std::vector<Triangle>& triangles,
                   const std::vector<EdgeUse>& edges, const std::function<std::string()>& remedy) {
  auto inputOf = [&](uint32_t v) { return where.inputIndex ? (*where.inputIndex)[v] : v; };
  // Edges first: more than two faces on an edge.
  std::size_t badEdges = 0, worstUses = 0;
  uint32_t first = kNone, firstOther = kNone;
  // Corners of a vertex are merged across every two-face edge at it; the merged groups
  // are the fans, and a manifold vertex has exactly one.
  DisjointSets fans(triangles.size() * 3);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const uint32_t a = static_cast<uint32_t>(edges[i].key >> 32), b = static_cast<uint32_t>(edges[i].key);
    if (j - i > 2) {
      ++badEdges;
      const uint32_t low = inputOf(a) < inputOf(b) ? a : b;
      if (first == kNone || inputOf(low) < inputOf(first)) {
        first = low;
        firstOther = low == a ? b : a;
        worstUses = j - i;
      }
    } else if (j - i == 2) {
      const uint32_t f = edges[i].face, g = edges[i + 1].face;
      for (uint32_t v : {a, b}) fans.unite(f * 3 + cornerOf(triangles[f], v), g * 3 + cornerOf(triangles[g], v));
    }
    i = j;
  }
  if (badEdges > 0)
    where.fail("is not edge-manifold: " + std::to_string(badEdges) +
               " edge(s) have more than two faces; the first joins " + where.vertex(first) + " and vertex " +
               std::to_string(inputOf(firstOther)) + " (" + std::to_string(worstUses) +
               " faces); " + remedy());

  std::vector<uint32_t> fanOf(where.positions->size(), kNone);
  std::size_t badVertices = 0;
  uint32_t firstVertex = kNone;
  for (uint32_t corner = 0; corner < triangles.size() * 3; ++corner) {
    const uint32_t v = triangles[corner / 3][corner % 3];
    const uint32_t fan = fans.find(corner);
    if (fanOf[v] == kNone) {
      fanOf[v] = fan;
    } else if (fanOf[v] != fan && fanOf[v] != kNone - 1) {
      fanOf[v] = kNone - 1;  // mark as counted
      ++badVertices;
      if (firstVertex == kNone || inputOf(v) < inputOf(firstVertex)) firstVertex = v;
    }
  }
  if (badVertices > 0)
    where.fail("is not vertex-manifold: " + std::to_string(badVertices) +
               " vertex(es) join separate fans of faces (surfaces touching at a point); the first is " +
               where.vertex(firstVertex) + "; " + remedy());
}

std::vector<uint32_t> orientConsistently(const MessageContext& where, std::vector<Triangle>& triangles,
                                         const std::vector<EdgeUse>& edges, std::size_t& componentCount) {
  const std::size_t faceCount = triangles.size();
  // Neighbour across each corner's edge, and whether it runs the edge the same way
  // (which means one of the two must be flipped).
  std::vector<uint32_t> neighbour(faceCount * 3, kNone);
  std::vector<uint8_t> sameWay(faceCount * 3, 0);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    if (edges[i].key != edges[i + 1].key) continue;
    const EdgeUse& e = edges[i];
    const EdgeUse& o = edges[i + 1];
    const uint8_t same = triangles[e.face][e.corner] == triangles[o.face][o.corner] ? 1 : 0;
    neighbour[e.face * 3 + e.corner] = o.face;
    neighbour[o.face * 3 + o.corner] = e.face;
    sameWay[e.face * 3 + e.corner] = sameWay[o.face * 3 + o.corner] = same;
  }
  std::vector<uint32_t> component(faceCount, kNone);
  std::vector<uint8_t> flip(faceCount, 0);
  std::vector<uint32_t> queue;
  componentCount = 0;
  for (uint32_t seed = 0; seed < faceCount; ++seed) {
    if (component[seed] != kNone) continue;
    const uint32_t id = static_cast<uint32_t>(componentCount++);
    queue.assign(1, seed);
    component[seed] = id;
    std::size_t flipped = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const uint32_t f = queue[head];
      for (uint32_t c = 0; c < 3; ++c) {
        const uint32_t g = neighbour[f * 3 + c];
        if (g == kNone) continue;
        const uint8_t wanted = flip[f] ^ sameWay[f * 3 + c];
        if (component[g] == kNone) {
          component[g] = id;
          flip[g] = wanted;
          flipped += wanted;
          queue.push_back(g);
        } else if (flip[g] != wanted) {
          where.fail("is not orientable (a Mobius-like surface): the faces cannot be oriented consistently "
                     "around the edge between " + where.vertex(triangles[f][c]) + " and " +
                     where.vertex(triangles[f][(c + 1) % 3]) + "; such a surface cannot be baked");
        }
      }
    }
    // Keep the orientation most faces of the component already had.
    if (2 * flipped > queue.size())
      for (uint32_t f : queue) flip[f] ^= 1;
  }
  for (std::size_t f = 0; f < faceCount; ++f)
    if (flip[f]) std::swap(triangles[f][1], triangles[f][2]);
  return component;
}

void keepLargestComponent(std::vector<glm::dvec3>& positions, std::vector<Triangle>& triangles,
                          std::vector<uint32_t>& inputIndex, const std::vector<uint32_t>& component,
                          std::size_t componentCount) {
  std::vector<std::size_t> size(componentCount, 0);
  for (uint32_t c : component) ++size[c];
  const uint32_t keep = static_cast<uint32_t>(std::max_element(size.begin(), size.end()) - size.begin());
  std::size_t out = 0;
  for (std::size_t f = 0; f < triangles.size(); ++f)
    if (component[f] == keep) triangles[out++] = triangles[f];
  triangles.resize(out);
  dropUnreferencedVertices(positions, triangles, inputIndex);
}

double signedVolume(const std::vector<glm::dvec3>& positions, const std::vector<Triangle>& triangles) {
  // Relative to the centroid of the bounding box, so that far-off-origin meshes keep precision.
  const BoundingBox box = boundingBox(positions);
  const glm::dvec3 origin = 0.5 * (box.min + box.max);
  double volume = 0.0;
  for (const Triangle& t : triangles)
    volume += glm::dot(positions[t[0]] - origin, glm::cross(positions[t[1]] - origin, positions[t[2]] - origin));
  return volume / 6.0;
}

}  // namespace cubist::mesh_checks
