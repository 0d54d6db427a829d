// ACC patch construction (acc_patches.h): mesh connectivity, the per-vertex limit stencils
// (position, tangents, twists) and the per-face Regular / Gregory control points.
#include "cubist/engine/acc_patches.h"

#include <cmath>
#include <numbers>
#include <string>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "cubist/engine/error.h"

namespace cubist {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

// Corner h = 4 * quad + k is also the half-edge from corner k to corner k+1 of that quad.
struct Connectivity {
  std::vector<uint32_t> twin;          // per half-edge: the opposite half-edge
  std::vector<uint32_t> vertexCorner;  // per vertex: one corner at it, or kNone
  std::vector<uint32_t> cornerCount;   // per vertex: number of corners at it
};

uint32_t cornerVertex(const QuadMesh& mesh, uint32_t h) { return mesh.quads[h / 4][h % 4]; }
uint32_t nextCorner(uint32_t h) { return (h & ~3u) | ((h + 1) & 3u); }
uint32_t prevCorner(uint32_t h) { return (h & ~3u) | ((h + 3) & 3u); }

std::string quadName(uint32_t h) { return "quad " + std::to_string(h / 4); }

void checkQuads(const QuadMesh& mesh) {
  const auto vertexCount = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.quads.size(); ++f) {
    const auto& q = mesh.quads[f];
    for (int k = 0; k < 4; ++k) {
      if (q[k] >= vertexCount) {
        throw InputError("ACC patches: quad " + std::to_string(f) + " names vertex " +
                         std::to_string(q[k]) + " but the mesh has " +
                         std::to_string(vertexCount) + "; fix the base mesh indices");
      }
      for (int l = k + 1; l < 4; ++l) {
        if (q[k] == q[l]) {
          throw InputError("ACC patches: quad " + std::to_string(f) + " repeats vertex " +
                           std::to_string(q[k]) + "; the base mesh needs proper quads");
        }
      }
    }
  }
}

Connectivity buildConnectivity(const QuadMesh& mesh) {
  const auto cornerTotal = static_cast<uint32_t>(4 * mesh.quads.size());
  Connectivity c;
  c.twin.assign(cornerTotal, kNone);
  c.vertexCorner.assign(mesh.positions.size(), kNone);
  c.cornerCount.assign(mesh.positions.size(), 0);
  auto key = [](uint32_t a, uint32_t b) { return (uint64_t{a} << 32) | b; };
  std::unordered_map<uint64_t, uint32_t> halfEdges;
  halfEdges.reserve(cornerTotal);
  for (uint32_t h = 0; h < cornerTotal; ++h) {
    const uint32_t a = cornerVertex(mesh, h);
    const uint32_t b = cornerVertex(mesh, nextCorner(h));
    const auto [it, inserted] = halfEdges.emplace(key(a, b), h);
    if (!inserted) {
      throw InputError("ACC patches: edge " + std::to_string(a) + "-" + std::to_string(b) +
                       " runs the same way in " + quadName(it->second) + " and " +
                       quadName(h) +
                       "; the base mesh must be edge-manifold and consistently oriented");
    }
    c.vertexCorner[a] = h;
    ++c.cornerCount[a];
  }
  for (uint32_t h = 0; h < cornerTotal; ++h) {
    const uint32_t a = cornerVertex(mesh, h);
    const uint32_t b = cornerVertex(mesh, nextCorner(h));
    const auto it = halfEdges.find(key(b, a));
    if (it == halfEdges.end()) {
      throw InputError("ACC patches: edge " + std::to_string(a) + "-" + std::to_string(b) +
                       " of " + quadName(h) +
                       " has no quad on its other side; the base mesh must be closed");
    }
    c.twin[h] = it->second;
  }
  return c;
}

// The 1-ring of a vertex, counter-clockwise seen from outside: edge neighbour e_i, then the
// diagonal d_i of face i = (v, e_i, d_i, e_{i+1}), whose corner at v is corner[i].
struct Ring {
  std::vector<uint32_t> edge;
  std::vector<uint32_t> diagonal;
  std::vector<uint32_t> corner;
};

Ring gatherRing(const QuadMesh& mesh, const Connectivity& c, uint32_t vertex) {
  Ring ring;
  const uint32_t start = c.vertexCorner[vertex];
  uint32_t h = start;
  do {
    ring.edge.push_back(cornerVertex(mesh, nextCorner(h)));
    ring.diagonal.push_back(cornerVertex(mesh, nextCorner(nextCorner(h))));
    ring.corner.push_back(h);
    // Face i+1 is across the edge v-e_{i+1}: the twin of this face's half-edge e_{i+1} -> v.
    h = c.twin[prevCorner(h)];
  } while (h != start && ring.corner.size() <= c.cornerCount[vertex]);
  if (ring.corner.size() != c.cornerCount[vertex]) {
    throw InputError("ACC patches: the quads at vertex " + std::to_string(vertex) +
                     " do not form one fan; the base mesh must be vertex-manifold");
  }
  if (ring.corner.size() < 3) {
    throw InputError("ACC patches: vertex " + std::to_string(vertex) + " has valence " +
                     std::to_string(ring.corner.size()) +
                     "; Catmull-Clark patches need valence 3 or more (remove the vertex)");
  }
  return ring;
}

// Per-vertex and per-half-edge quantities of the Catmull-Clark limit, in double.
struct LimitData {
  std::vector<glm::dvec3> position;     // per vertex: limit position
  std::vector<glm::dvec3> edgePoint;    // per half-edge a->b: Bezier edge point next to a
  std::vector<glm::dvec3> twistPlus;    // per corner: r_i of the corner's face
  std::vector<glm::dvec3> twistMinus;   // per corner: r_{i+1}
  std::vector<glm::vec3> positionF;     // the same, converted to float exactly once
  std::vector<glm::vec3> edgePointF;
};

// Scale of the limit tangents that makes them Bezier edge points (1/2 for valence 4).
double tangentScale(std::size_t valence) {
  const double n = static_cast<double>(valence);
  const double c = std::cos(2.0 * std::numbers::pi / n);
  return 16.0 / (n * (c + 5.0 + std::sqrt((c + 9.0) * (c + 1.0))));
}

void computeVertexLimit(const QuadMesh& mesh, const Ring& ring, uint32_t vertex,
                        LimitData& limit) {
  const auto& x = mesh.positions;
  const std::size_t n = ring.corner.size();
  const double nd = static_cast<double>(n);
  // q_i: the limit stencil split per face; their mean is the limit position.
  std::vector<glm::dvec3> q(n);
  glm::dvec3 p{0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ip = (i + 1) % n;
    q[i] = (nd * x[vertex] + 2.0 * x[ring.edge[i]] + 2.0 * x[ring.edge[ip]] +
            x[ring.diagonal[i]]) / (nd + 5.0);
    p += q[i];
  }
  p /= nd;
  glm::dvec3 t0{0.0};
  glm::dvec3 t1{0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 m = 0.5 * (q[(i + n - 1) % n] + q[i]);
    const double angle = 2.0 * std::numbers::pi * static_cast<double>(i) / nd;
    t0 += std::cos(angle) * m;
    t1 += std::sin(angle) * m;
  }
  const double scale = tangentScale(n);
  t0 *= scale;
  t1 *= scale;
  limit.position[vertex] = p;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ip = (i + 1) % n;
    const std::size_t im = (i + n - 1) % n;
    const double angle = 2.0 * std::numbers::pi * static_cast<double>(i) / nd;
    const uint32_t h = ring.corner[i];
    limit.edgePoint[h] = p + std::cos(angle) * t0 + std::sin(angle) * t1;
    // Twist of face i: pulls the face points into face i, away from face i-1.
    limit.twistPlus[h] = (x[ring.edge[ip]] - x[ring.edge[im]]) / 3.0 +
                         (x[ring.diagonal[i]] - x[ring.diagonal[im]]) / 6.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    limit.twistMinus[ring.corner[i]] = limit.twistPlus[ring.corner[(i + 1) % n]];
  }
}

LimitData computeLimitData(const QuadMesh& mesh, const Connectivity& c,
                           std::vector<uint32_t>& valences) {
  LimitData limit;
  const std::size_t corners = c.twin.size();
  limit.position.assign(mesh.positions.size(), glm::dvec3{0.0});
  limit.edgePoint.assign(corners, glm::dvec3{0.0});
  limit.twistPlus.assign(corners, glm::dvec3{0.0});
  limit.twistMinus.assign(corners, glm::dvec3{0.0});
  valences.assign(mesh.positions.size(), 0);
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    if (c.vertexCorner[v] == kNone) continue;
    const Ring ring = gatherRing(mesh, c, v);
    valences[v] = static_cast<uint32_t>(ring.corner.size());
    computeVertexLimit(mesh, ring, v, limit);
  }
  limit.positionF.resize(limit.position.size());
  for (std::size_t v = 0; v < limit.position.size(); ++v) {
    limit.positionF[v] = glm::vec3(limit.position[v]);
  }
  limit.edgePointF.resize(corners);
  for (std::size_t h = 0; h < corners; ++h) limit.edgePointF[h] = glm::vec3(limit.edgePoint[h]);
  return limit;
}

void put(std::vector<float>& out, const glm::vec3& p) {
  out.push_back(p.x);
  out.push_back(p.y);
  out.push_back(p.z);
}

// Regular face: the bicubic B-spline in Bezier form. Corner and edge points are the shared
// limit values (for valence 4 they are the B-spline's); the interior points depend on the
// face's own four vertices only: (4 own + 2 each neighbour + 1 opposite) / 9.
void appendRegular(const QuadMesh& mesh, const Connectivity& c, const LimitData& limit,
                   uint32_t face, std::vector<float>& out) {
  const auto& q = mesh.quads[face];
  const auto& x = mesh.positions;
  const uint32_t h = 4 * face;
  glm::vec3 b[16];
  b[0] = limit.positionF[q[0]];
  b[3] = limit.positionF[q[1]];
  b[15] = limit.positionF[q[2]];
  b[12] = limit.positionF[q[3]];
  b[1] = limit.edgePointF[h + 0];
  b[2] = limit.edgePointF[c.twin[h + 0]];
  b[7] = limit.edgePointF[h + 1];
  b[11] = limit.edgePointF[c.twin[h + 1]];
  b[14] = limit.edgePointF[h + 2];
  b[13] = limit.edgePointF[c.twin[h + 2]];
  b[8] = limit.edgePointF[h + 3];
  b[4] = limit.edgePointF[c.twin[h + 3]];
  auto inner = [&](int k) {
    return glm::vec3((4.0 * x[q[k]] + 2.0 * x[q[(k + 1) % 4]] + 2.0 * x[q[(k + 3) % 4]] +
                      x[q[(k + 2) % 4]]) / 9.0);
  };
  b[5] = inner(0);
  b[6] = inner(1);
  b[10] = inner(2);
  b[9] = inner(3);
  for (const auto& p : b) put(out, p);
}

double cosValence(uint32_t valence) {
  return std::cos(2.0 * std::numbers::pi / static_cast<double>(valence));
}

// Gregory face (ACC-2): per corner P, Ep, Em (shared values) and the face points
//   Fp = (c_+ P + (3 - 2 c - c_+) Ep + 2 c Em' + r_i) / 3
//   Fm = (c_- P + (3 - 2 c - c_-) Em + 2 c Ep' - r_{i+1}) / 3
// with c = cos(2 pi / n) of this corner, c_+ / c_- of the next / previous corner, Em' the
// next corner's edge point back towards this one and Ep' the previous corner's.
void appendGregory(const QuadMesh& mesh, const Connectivity& c, const LimitData& limit,
                   const std::vector<uint32_t>& valences, uint32_t face,
                   std::vector<float>& out) {
  const auto& q = mesh.quads[face];
  for (uint32_t k = 0; k < 4; ++k) {
    const uint32_t h = 4 * face + k;
    const uint32_t hm = prevCorner(h);
    const double cs = cosValence(valences[q[k]]);
    const double cp = cosValence(valences[q[(k + 1) % 4]]);
    const double cm = cosValence(valences[q[(k + 3) % 4]]);
    const glm::dvec3& p = limit.position[q[k]];
    const glm::dvec3& ep = limit.edgePoint[h];
    const glm::dvec3& em = limit.edgePoint[c.twin[hm]];
    const glm::dvec3& emNext = limit.edgePoint[c.twin[h]];
    const glm::dvec3& epPrev = limit.edgePoint[hm];
    const glm::dvec3 fp =
        (cp * p + (3.0 - 2.0 * cs - cp) * ep + 2.0 * cs * emNext + limit.twistPlus[h]) / 3.0;
    const glm::dvec3 fm =
        (cm * p + (3.0 - 2.0 * cs - cm) * em + 2.0 * cs * epPrev - limit.twistMinus[h]) / 3.0;
    put(out, limit.positionF[q[k]]);
    put(out, limit.edgePointF[h]);
    put(out, limit.edgePointF[c.twin[hm]]);
    put(out, glm::vec3(fp));
    put(out, glm::vec3(fm));
  }
}

}  // namespace

uint32_t quadEdgeFlags(const std::array<uint32_t, 4>& q) {
  uint32_t flags = 0;
  if (q[0] > q[1]) flags |= 1u;
  if (q[1] > q[2]) flags |= 2u;
  if (q[3] > q[2]) flags |= 4u;
  if (q[0] > q[3]) flags |= 8u;
  return flags;
}

AccPatches buildAccPatches(const QuadMesh& mesh, const AccBuildOptions& options) {
  checkQuads(mesh);
  const Connectivity connectivity = buildConnectivity(mesh);
  AccPatches result;
  const LimitData limit = computeLimitData(mesh, connectivity, result.valences);
  result.patches.reserve(mesh.quads.size());
  result.controlPoints.reserve(mesh.quads.size() * 3 * kAccGregoryPointCount);
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    const auto& q = mesh.quads[f];
    bool regular = !options.gregoryEverywhere;
    for (uint32_t v : q) regular = regular && result.valences[v] == 4;
    AccPatch patch;
    patch.firstFloat = static_cast<uint32_t>(result.controlPoints.size());
    patch.edgeFlags = quadEdgeFlags(q);
    if (regular) {
      patch.kind = AccPatchKind::Regular;
      patch.pointCount = kAccRegularPointCount;
      appendRegular(mesh, connectivity, limit, f, result.controlPoints);
    } else {
      patch.kind = AccPatchKind::Gregory;
      patch.pointCount = kAccGregoryPointCount;
      appendGregory(mesh, connectivity, limit, result.valences, f, result.controlPoints);
    }
    result.patches.push_back(patch);
  }
  return result;
}

}  // namespace cubist
