// Untangling by the foldover-free energy (see map_untangle_energy.h).
#include "cubist/baker/map/repair/untangle_energy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat2x2.hpp>
#include <glm/matrix.hpp>

namespace cubist::detail {
namespace {

std::array<uint32_t, 3> cornersOf(const GridSurface& grid, uint32_t t) {
  const auto& q = grid.domain.quads[t / 2];
  return t % 2 == 0 ? std::array<uint32_t, 3>{q[0], q[1], q[2]} : std::array<uint32_t, 3>{q[0], q[2], q[3]};
}

// A grid triangle on P, scaled to M's area, in a frame of its own: the inverse of its edge
// matrix [e1 e2] and its area.
struct Reference {
  glm::dmat2 inverse{1.0};
  double area = 0.0;
};

Reference referenceOf(const GridSurface& grid, uint32_t t, double scale) {
  const auto c = cornersOf(grid, t);
  const auto& P = grid.domain.positions;
  const glm::dvec3 e1 = scale * (P[c[1]] - P[c[0]]), e2 = scale * (P[c[2]] - P[c[0]]);
  const double l1 = glm::length(e1);
  const glm::dvec3 u = e1 / l1;
  const double x2 = glm::dot(e2, u), y2 = glm::length(e2 - x2 * u);
  // [e1 e2] = [[l1, x2], [0, y2]] in the frame (u, the unit part of e2 across u); glm's
  // matrices are built column by column.
  return {glm::dmat2(1.0 / l1, 0.0, -x2 / (l1 * y2), 1.0 / y2), 0.5 * l1 * y2};
}

double chi(double det, double eps) { return 0.5 * (det + std::sqrt(eps * eps + det * det)); }

class RegionEnergy {
public:
  RegionEnergy(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map, double areaScale,
               double theta)
      : mesh_(mesh), grid_(grid), map_(map), scale_(areaScale), theta_(theta) {}

  // The Jacobian's determinant and squared norm for triangle t, with grid vertex v (one of its
  // corners, or none) at x on mesh triangle `onMesh`.
  std::pair<double, double> shape(uint32_t t, uint32_t v, const glm::dvec3& x, uint32_t onMesh) const {
    const glm::dmat2 J = tangentJacobian(t, v, x, onMesh).J;  // J[column][row]
    return {glm::determinant(J), J[0][0] * J[0][0] + J[1][0] * J[1][0] + J[0][1] * J[0][1] + J[1][1] * J[1][1]};
  }

  double term(uint32_t t, uint32_t v, const glm::dvec3& x, uint32_t onMesh, double eps) const {
    const auto [det, norm] = shape(t, v, x, onMesh);
    return reference(t).area * ((1.0 - theta_) * norm + theta_ * (det * det + 1.0)) / chi(det, eps);
  }

  // Triangle t's energy at the map as it is, and its gradient and Hessian in the move d of its
  // corner v along (b1, b2) (M's normal under each corner held): J is affine in d, J0 + (P d) w^T,
  // so its squared norm is quadratic and its determinant affine in d.
  struct Local {
    double energy = 0.0;
    glm::dvec2 gradient{0.0};
    glm::dmat2 hessian{0.0};
  };
  Local local(uint32_t t, uint32_t v, const glm::dvec3& b1, const glm::dvec3& b2, double eps) const {
    const auto c = cornersOf(grid_, t);
    const Reference& r = reference(t);
    const auto [t1, t2, J] = tangentJacobian(t, UINT32_MAX, {}, 0);
    // Corner k's row of the inverse edge matrix: moving it by u adds u w^T to J.
    const glm::dmat2& inverse = r.inverse;
    const glm::dvec2 row0(inverse[0][0], inverse[1][0]), row1(inverse[0][1], inverse[1][1]);
    const glm::dvec2 w = v == c[1] ? row0 : v == c[2] ? row1 : -(row0 + row1);
    const double det = glm::determinant(J);
    const double norm = glm::dot(J[0], J[0]) + glm::dot(J[1], J[1]);
    const glm::dvec2 Jw = J * w;
    // d det / d u = adj(J)^T w.
    const glm::dvec2 cofactor(w.x * J[1][1] - w.y * J[0][1], -w.x * J[1][0] + w.y * J[0][0]);
    const double root = std::sqrt(eps * eps + det * det);
    const double x = 0.5 * (det + root), x1 = 0.5 * (1.0 + det / root), x2 = 0.5 * eps * eps / (root * root * root);
    const double N = (1.0 - theta_) * norm + theta_ * (det * det + 1.0);
    const glm::dvec2 dN = 2.0 * (1.0 - theta_) * Jw + 2.0 * theta_ * det * cofactor;
    const glm::dmat2 ccT = glm::outerProduct(cofactor, cofactor);
    const glm::dmat2 ddN = 2.0 * (1.0 - theta_) * glm::dot(w, w) * glm::dmat2(1.0) + 2.0 * theta_ * ccT;
    const glm::dvec2 gradient = dN / x - N * x1 / (x * x) * cofactor;
    const glm::dmat2 hessian = ddN / x - (x1 / (x * x)) * (glm::outerProduct(dN, cofactor) + glm::outerProduct(cofactor, dN)) +
                               N * (2.0 * x1 * x1 / (x * x * x) - x2 / (x * x)) * ccT;
    // u = P d, P's columns the tangent directions (b1, b2) in the triangle's frame.
    const glm::dmat2 P(glm::dot(t1, b1), glm::dot(t2, b1), glm::dot(t1, b2), glm::dot(t2, b2));
    return {r.area * N / x, r.area * (glm::transpose(P) * gradient), r.area * (glm::transpose(P) * hessian * P)};
  }

  const Reference& reference(uint32_t t) const {
    auto [it, fresh] = references_.try_emplace(t);
    if (fresh) it->second = referenceOf(grid_, t, scale_);
    return it->second;
  }

private:
  struct TangentJacobian {
    glm::dvec3 t1, t2;  // the tangent plane of the sum of the corners' mesh face normals
    glm::dmat2 J;       // P -> that plane
  };
  // Triangle t's map from P into its tangent plane, with grid vertex v (one of its corners, or
  // none) at x on mesh triangle `onMesh`.
  TangentJacobian tangentJacobian(uint32_t t, uint32_t v, const glm::dvec3& x, uint32_t onMesh) const {
    const auto c = cornersOf(grid_, t);
    std::array<glm::dvec3, 3> X;
    glm::dvec3 normal(0.0);
    for (std::size_t k = 0; k < 3; ++k) {
      const bool moved = c[k] == v;
      X[k] = moved ? x : map_.position[c[k]];
      normal += faceNormal(moved ? onMesh : map_.meshTriangle[c[k]]);
    }
    const double length = glm::length(normal);
    const auto [t1, t2] = tangentBasis(length > 0.0 ? normal / length : glm::dvec3(0, 0, 1));
    const glm::dvec3 E1 = X[1] - X[0], E2 = X[2] - X[0];
    const glm::dmat2 edges(glm::dot(E1, t1), glm::dot(E1, t2), glm::dot(E2, t1), glm::dot(E2, t2));
    return {t1, t2, edges * reference(t).inverse};
  }

  glm::dvec3 faceNormal(uint32_t t) const {
    const auto& f = mesh_.triangles[t];
    const auto& p = mesh_.positions;
    return glm::cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]);
  }

  const TriangleMesh& mesh_;
  const GridSurface& grid_;
  const MapSamples& map_;
  double scale_, theta_;
  mutable std::unordered_map<uint32_t, Reference> references_;
};

// One Newton step in v's tangent plane on the energy of v's triangles, shortened until it lowers
// that energy measured on M. Whether v moved.
bool relaxVertex(const RegionEnergy& energy, const MeshProjector& projector, const Adjacency& trianglesOfVertex,
                 MapSamples& map, uint32_t v, double eps) {
  const glm::dvec3 x0 = map.position[v];
  const uint32_t onMesh = map.meshTriangle[v];
  const glm::dvec3& n = projector.normal(onMesh);
  if (glm::dot(n, n) == 0.0) return false;
  const auto [b1, b2] = tangentBasis(n);
  const uint32_t first = trianglesOfVertex.offsets[v], last = trianglesOfVertex.offsets[v + 1];
  const auto at = [&](const glm::dvec3& x, uint32_t triangle) {
    double e = 0.0;
    for (uint32_t slot = first; slot < last; ++slot) e += energy.term(trianglesOfVertex.items[slot], v, x, triangle, eps);
    return e;
  };
  // The step's scale: v's triangles' size on P, scaled to M.
  double reach = 0.0;
  for (uint32_t slot = first; slot < last; ++slot) reach += std::sqrt(energy.reference(trianglesOfVertex.items[slot]).area);
  reach /= double(std::max(1u, last - first));
  double e0 = 0.0;
  glm::dvec2 g(0.0);
  glm::dmat2 H(0.0);
  for (uint32_t slot = first; slot < last; ++slot) {
    const auto l = energy.local(trianglesOfVertex.items[slot], v, b1, b2, eps);
    e0 += l.energy;
    g += l.gradient;
    H += l.hessian;
  }
  const double det = glm::determinant(H);
  double dx, dy;
  if (H[0][0] > 0.0 && det > 0.0) {  // Newton
    const glm::dvec2 d = -(glm::inverse(H) * g);
    dx = d.x;
    dy = d.y;
  } else {  // steepest descent, a quarter of the reach
    const double norm = glm::length(g);
    if (!(norm > 0.0)) return false;
    dx = -0.25 * reach * g.x / norm;
    dy = -0.25 * reach * g.y / norm;
  }
  const double length = std::hypot(dx, dy);
  if (!(length > 0.0) || !std::isfinite(length)) return false;
  const double limit = 0.5 * reach;  // the walk onto M follows short moves
  if (length > limit) dx *= limit / length, dy *= limit / length;
  for (double alpha = 1.0; alpha > 1.0 / 256.0; alpha *= 0.5) {
    uint32_t triangle = onMesh;
    const glm::dvec3 x = projector.project(x0 + alpha * (dx * b1 + dy * b2), triangle);
    if (at(x, triangle) < e0) {
      map.position[v] = x;
      map.meshTriangle[v] = triangle;
      return true;
    }
  }
  return false;
}

}  // namespace

void untangleByEnergy(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                      const MeshProjector& projector, const Adjacency& trianglesOfVertex,
                      const std::vector<uint32_t>& region, double areaScale, const FoldoverFreeOptions& options) {
  const std::vector<uint32_t> triangles = itemsOf(trianglesOfVertex, region);
  const RegionEnergy energy(mesh, grid, map, areaScale, options.theta);
  const auto smallestDet = [&] {
    double smallest = std::numeric_limits<double>::infinity();
    for (uint32_t t : triangles) smallest = std::min(smallest, energy.shape(t, UINT32_MAX, {}, 0).first);
    return smallest;
  };
  const auto total = [&](double eps) {
    double e = 0.0;
    for (uint32_t t : triangles) e += energy.term(t, UINT32_MAX, {}, 0, eps);
    return e;
  };
  double smallest = smallestDet();
  if (smallest > 0.0) return;
  // Garanzha et al.'s schedule: eps starts where the worst fold's chi is still moderate, and
  // after each minimisation falls with the energy's relative decrease sigma.
  double eps = std::sqrt(1e-8 + 0.04 * smallest * smallest);
  double bestSmallest = smallest;
  int stalled = 0;  // regularisations since the worst determinant last rose
  const auto minimise = [&](double at) {
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
      bool moved = false;
      for (uint32_t v : region) moved |= relaxVertex(energy, projector, trianglesOfVertex, map, v, at);
      if (!moved) break;
    }
  };
  // Once open, the last folds are only just so (slivers): the schedule runs on a few more
  // regularisations, and the region where its smallest determinant was largest is kept.
  std::vector<glm::dvec3> openPosition;
  std::vector<uint32_t> openTriangle;
  double openSmallest = 0.0;
  int polishLeft = options.polish;
  for (int outer = 0; outer < options.outerIterations && stalled < options.patience; ++outer) {
    const double before = total(eps);
    minimise(eps);
    smallest = smallestDet();
    if (smallest > openSmallest) {
      openSmallest = smallest;
      openPosition.clear();
      openTriangle.clear();
      for (uint32_t v : region) openPosition.push_back(map.position[v]), openTriangle.push_back(map.meshTriangle[v]);
    }
    if (openSmallest > 0.0 && polishLeft-- <= 0) break;
    if (smallest > bestSmallest) {
      bestSmallest = smallest;
      stalled = 0;
    } else {
      ++stalled;
    }
    const double sigma = std::max(1.0 - total(eps) / before, 0.1);
    const double mu = (1.0 - sigma) * chi(smallest, eps);
    eps = smallest < mu ? 2.0 * std::sqrt(mu * (mu - smallest)) : 1e-10;
  }
  if (openSmallest > 0.0)
    for (std::size_t i = 0; i < region.size(); ++i)
      map.position[region[i]] = openPosition[i], map.meshTriangle[region[i]] = openTriangle[i];
}

}  // namespace cubist::detail
