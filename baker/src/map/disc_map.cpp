#include "cubist/baker/map/disc_map.h"

#include <Eigen/SparseLU>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "cubist/engine/error.h"
#include "cubist/baker/common/dirichlet_system.h"

namespace cubist {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double angleAt(const glm::dvec3& apex, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 u = a - apex, v = b - apex;
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

}  // namespace

std::vector<glm::dvec2> circleBoundary(const std::vector<glm::dvec3>& positions,
                                       const std::vector<uint32_t>& loop,
                                       const std::vector<DiscBoundaryAnchor>& anchors) {
  const std::size_t n = loop.size();
  CUBIST_ASSERT(n >= 3, "a boundary loop has at least three vertices");
  std::vector<double> cumulative(n + 1, 0.0);  // arc length from loop[0]
  for (std::size_t i = 0; i < n; ++i)
    cumulative[i + 1] = cumulative[i] + glm::length(positions[loop[(i + 1) % n]] - positions[loop[i]]);

  std::vector<DiscBoundaryAnchor> spans = anchors;
  if (spans.empty()) spans.push_back({0, 0.0});
  std::vector<glm::dvec2> uv(n);
  for (std::size_t a = 0; a < spans.size(); ++a) {
    const DiscBoundaryAnchor& from = spans[a];
    const DiscBoundaryAnchor& to = spans[(a + 1) % spans.size()];
    const double endAngle = (a + 1 == spans.size()) ? spans[0].angle + kTwoPi : to.angle;
    CUBIST_ASSERT(endAngle > from.angle, "anchor angles increase along the loop");
    std::size_t count = (to.boundaryIndex + n - from.boundaryIndex) % n;
    if (count == 0) count = n;  // a single anchor spans the whole loop
    auto arcAt = [&](std::size_t k) {  // arc length from `from` to the k-th vertex after it
      const std::size_t i = from.boundaryIndex;
      return i + k <= n ? cumulative[i + k] - cumulative[i]
                        : cumulative[n] - cumulative[i] + cumulative[i + k - n];
    };
    const double spanLength = arcAt(count);
    for (std::size_t k = 0; k < count; ++k) {
      const double t = spanLength > 0.0 ? arcAt(k) / spanLength : double(k) / double(count);
      const double angle = from.angle + t * (endAngle - from.angle);
      uv[(from.boundaryIndex + k) % n] = {std::cos(angle), std::sin(angle)};
    }
  }
  return uv;
}

namespace {

// L2 stretch (Sander et al. 2001) of the map uv -> positions: per vertex the 3D-area-weighted
// root mean square of its triangles' stretch, and the patch's overall value. The disc's
// area is fixed, so the global scale between uv and 3D does not matter for the reweighting.
struct Stretch {
  std::vector<double> perVertex;
  double total = 0.0;
};

Stretch measureStretch(const std::vector<glm::dvec3>& positions, const std::vector<std::array<uint32_t, 3>>& triangles,
                       const std::vector<glm::dvec2>& uv) {
  Stretch out;
  std::vector<double> num(positions.size(), 0.0), den(positions.size(), 0.0);
  double sum = 0.0, area3 = 0.0, areaUv = 0.0;
  for (const auto& t : triangles) {
    const glm::dvec2 q1 = uv[t[0]], q2 = uv[t[1]], q3 = uv[t[2]];
    const double twiceArea = (q2.x - q1.x) * (q3.y - q1.y) - (q3.x - q1.x) * (q2.y - q1.y);
    const glm::dvec3 &p1 = positions[t[0]], &p2 = positions[t[1]], &p3 = positions[t[2]];
    const double a3 = 0.5 * glm::length(glm::cross(p2 - p1, p3 - p1));
    if (!(twiceArea > 0.0) || !(a3 > 0.0)) continue;
    const glm::dvec3 ss = (p1 * (q2.y - q3.y) + p2 * (q3.y - q1.y) + p3 * (q1.y - q2.y)) / twiceArea;
    const glm::dvec3 st = (p1 * (q3.x - q2.x) + p2 * (q1.x - q3.x) + p3 * (q2.x - q1.x)) / twiceArea;
    const double s2 = 0.5 * (glm::dot(ss, ss) + glm::dot(st, st));
    for (uint32_t v : t) {
      num[v] += a3 * s2;
      den[v] += a3;
    }
    sum += a3 * s2;
    area3 += a3;
    areaUv += 0.5 * twiceArea;
  }
  out.perVertex.assign(positions.size(), 1.0);
  for (std::size_t v = 0; v < positions.size(); ++v)
    if (den[v] > 0.0) out.perVertex[v] = std::sqrt(num[v] / den[v]);
  out.total = area3 > 0.0 ? std::sqrt(sum / area3 * areaUv / area3) : 0.0;
  return out;
}

}  // namespace

std::vector<glm::dvec2> harmonicDiscMap(const std::vector<glm::dvec3>& positions,
                                        const std::vector<std::array<uint32_t, 3>>& triangles,
                                        const std::vector<uint32_t>& boundaryLoop,
                                        const std::vector<glm::dvec2>& boundaryUv, const DiscMapOptions& options) {
  CUBIST_ASSERT(boundaryLoop.size() == boundaryUv.size(), "one uv per boundary vertex");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<glm::dvec2> uv(positions.size(), glm::dvec2(kNaN));

  // Unknowns are the interior vertices of the patch; -1 marks boundary or unused vertices.
  std::vector<int> unknown(positions.size(), -2);
  for (const auto& t : triangles)
    for (uint32_t v : t) unknown[v] = -1;
  for (std::size_t i = 0; i < boundaryLoop.size(); ++i) {
    unknown[boundaryLoop[i]] = -3;
    uv[boundaryLoop[i]] = boundaryUv[i];
  }
  int count = 0;
  for (int& u : unknown) u = (u == -1) ? count++ : -1;
  if (count == 0) return uv;

  // Mean-value weight of edge (i,j) seen from i: (tan(a/2) + tan(b/2)) / |xj - xi|, where a
  // and b are the angles at i of the two triangles sharing the edge. Accumulated per triangle.
  struct WeightedEdge {
    int row;
    uint32_t other;
    double weight;
  };
  std::vector<WeightedEdge> edges;
  edges.reserve(triangles.size() * 6);
  for (const auto& t : triangles) {
    for (int c = 0; c < 3; ++c) {
      const uint32_t i = t[c], j = t[(c + 1) % 3], k = t[(c + 2) % 3];
      const int row = unknown[i];
      if (row < 0) continue;
      const double halfTan = std::tan(0.5 * angleAt(positions[i], positions[j], positions[k]));
      for (uint32_t other : {j, k})
        edges.push_back({row, other, halfTan / std::max(glm::length(positions[other] - positions[i]), 1e-300)});
    }
  }
  // Each solve scales edge (i, j)'s weight by factor[j] > 0: still a convex combination, so
  // still an embedding.
  std::vector<double> factor(positions.size(), 1.0);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  bool analysed = false;
  const auto solve = [&] {
    detail::DirichletSystem dirichlet(count, 2);
    dirichlet.reserve(edges.size() * 2);
    for (const WeightedEdge& e : edges)
      dirichlet.couple(e.row, unknown[e.other], e.weight * factor[e.other], [&] { return uv[e.other]; });
    const Eigen::SparseMatrix<double> system = dirichlet.matrix();
    if (!analysed) solver.analyzePattern(system);
    analysed = true;
    solver.factorize(system);
    CUBIST_ASSERT(solver.info() == Eigen::Success, "mean-value system of a disc is non-singular");
    const Eigen::VectorXd u = solver.solve(dirichlet.rhs().col(0)), v = solver.solve(dirichlet.rhs().col(1));
    for (std::size_t vertex = 0; vertex < positions.size(); ++vertex)
      if (unknown[vertex] >= 0) uv[vertex] = {u[unknown[vertex]], v[unknown[vertex]]};
  };
  solve();
  if (options.stretchIterations <= 0) return uv;
  // Stretch minimisation (Yoshizawa, Belyaev and Seidel 2004): weights toward vertices whose
  // neighbourhood the map stretches are lowered, which gives those parts more of the disc;
  // kept while the patch's L2 stretch falls.
  Stretch stretch = measureStretch(positions, triangles, uv);
  std::vector<glm::dvec2> best = uv;
  for (int iteration = 0; iteration < options.stretchIterations; ++iteration) {
    for (std::size_t v = 0; v < positions.size(); ++v)
      factor[v] /= std::pow(std::max(stretch.perVertex[v], 1e-12), options.stretchExponent);
    solve();
    const Stretch next = measureStretch(positions, triangles, uv);
    if (!(next.total < stretch.total)) break;
    stretch = next;
    best = uv;
  }
  return best;
}

std::size_t countFlippedTriangles(const std::vector<glm::dvec2>& uv,
                                  const std::vector<std::array<uint32_t, 3>>& triangles) {
  std::size_t flipped = 0;
  for (const auto& t : triangles) {
    const glm::dvec2 a = uv[t[1]] - uv[t[0]], b = uv[t[2]] - uv[t[0]];
    if (!(a.x * b.y - a.y * b.x > 0.0)) ++flipped;
  }
  return flipped;
}

}  // namespace cubist
