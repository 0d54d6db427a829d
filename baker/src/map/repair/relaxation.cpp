// As-rigid-as-possible relaxation of phi on S_n (beyond the paper; see polycube_map.h).
//
// The paper's global smoothing takes explicit steps of the uniform grid Laplacian. Those reach
// only a few grid edges per hundred steps, so the far ends of a big patch stay where its disc
// map compressed them, and their fixed point is the harmonic (nearly conformal) map, which does
// nothing for area. Here phi is pulled toward an isometry of P (scaled to M's area) instead:
// the ARAP energy sum_t A_t |J_t - R_t|^2, with R_t the rotation in M's tangent plane nearest
// to the grid triangle's Jacobian J_t (the local step), or that rotation scaled toward the
// nearest similarity's scale (RelaxationOptions::conformalBlend: the paper measures angle
// distortion, which an isometry trades for area). Each iteration solves for the whole
// grid at once: every vertex moves in M's tangent plane at its image (two unknowns per vertex),
// the energy linearised there (a Gauss-Newton step) with a Levenberg-Marquardt damping that
// keeps moves short where the tangent planes are poor; then each vertex is projected back onto
// M. A step that raises the energy is refused and retried with more damping. The stroke
// samples' grid vertices are held by springs to where the patch maps put them, so the map keeps
// the artist's correspondences; hard pins made their neighbours fold. With
// RelaxationOptions::injective the unfolded triangles are held to a barrier energy instead
// (SLIM's proxy makes each iteration the same weighted least-squares solve) and a step that
// would fold one is shortened.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Dense>
#include <omp.h>
#include <glm/geometric.hpp>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/map/repair/relaxation.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/error.h"
#include "cubist/baker/map/repair/block_assembly.h"
#include "cubist/baker/map/mesh_projector.h"
#include "cubist/baker/common/parallel_gather.h"

namespace cubist {
namespace {

using detail::MeshProjector;
using detail::tangentBasis;

// One grid triangle of S_n: its corners and the gradients of their hat functions in the
// triangle's own frame on P, scaled so that P's total area equals M's; phi's Jacobian there
// is J = sum_k x_k g_k^T (3 x 2).
struct ArapTriangle {
  std::array<uint32_t, 3> v;
  std::array<glm::dvec2, 3> gradient;
  double area;
};

std::vector<ArapTriangle> arapTriangles(const GridSurface& grid, const std::vector<glm::dvec3>& image) {
  const auto& P = grid.domain.positions;
  double domainArea = 0.0, imageArea = 0.0;
  for (const auto& q : grid.domain.quads)
    for (const auto& t : {std::array<uint32_t, 3>{q[0], q[1], q[2]}, std::array<uint32_t, 3>{q[0], q[2], q[3]}}) {
      domainArea += triangleArea(P[t[0]], P[t[1]], P[t[2]]);
      imageArea += triangleArea(image[t[0]], image[t[1]], image[t[2]]);
    }
  const double globalScale = std::sqrt(imageArea / domainArea);
  std::vector<ArapTriangle> triangles;
  triangles.reserve(grid.domain.quads.size() * 2);
  for (const auto& q : grid.domain.quads) {
    for (const auto& t : {std::array<uint32_t, 3>{q[0], q[1], q[2]}, std::array<uint32_t, 3>{q[0], q[2], q[3]}}) {
      const glm::dvec3 e1 = P[t[1]] - P[t[0]], e2 = P[t[2]] - P[t[0]];
      const glm::dvec3 x = glm::normalize(e1);
      const glm::dvec3 y = glm::normalize(e2 - glm::dot(e2, x) * x);
      const double u1 = globalScale * glm::dot(e1, x), u2 = globalScale * glm::dot(e2, x);
      const double v2 = globalScale * glm::dot(e2, y);
      const glm::dvec2 r1(1.0 / u1, -u2 / (u1 * v2)), r2(0.0, 1.0 / v2);  // rows of [e1 e2]^-1
      triangles.push_back({t, {-r1 - r2, r1, r2}, 0.5 * u1 * v2});
    }
  }
  return triangles;
}

struct Jacobian {
  glm::dvec3 du, dv;  // columns
};

Jacobian jacobianOf(const ArapTriangle& t, const std::vector<glm::dvec3>& x) {
  Jacobian j{glm::dvec3(0.0), glm::dvec3(0.0)};
  for (int k = 0; k < 3; ++k) {
    j.du += x[t.v[k]] * t.gradient[k].x;
    j.dv += x[t.v[k]] * t.gradient[k].y;
  }
  return j;
}

// The local step: the rotation nearest to J among those that keep M's orientation, as two
// orthonormal columns in M's tangent plane there (normal `n`), scaled by
// (1 - conformalBlend) + conformalBlend * s, s the scale of the similarity nearest to J:
// 0 is ARAP's isometry, 1 the as-similar-as-possible (conformal) fit.
Jacobian nearestTarget(const Jacobian& j, const glm::dvec3& n, double conformalBlend) {
  const auto [t1, t2] = tangentBasis(n);
  const double a = glm::dot(t1, j.du), b = glm::dot(t1, j.dv), c = glm::dot(t2, j.du), d = glm::dot(t2, j.dv);
  const double angle = std::atan2(c - b, a + d);  // maximises trace(R^T J) over rotations R
  const double cs = std::cos(angle), sn = std::sin(angle);
  const double similarityScale = 0.5 * ((a + d) * cs + (c - b) * sn);
  const double scale = (1.0 - conformalBlend) + conformalBlend * similarityScale;
  return {scale * (cs * t1 + sn * t2), scale * (-sn * t1 + cs * t2)};
}

// A triangle's part of the Gauss-Newton system: A (J - R)^T metric (J - R) column by column,
// R the local step's target and metric a 3 x 3 weight (the identity for ARAP).
struct LocalFit {
  Jacobian target;
  glm::dmat3 metric;
};

class ArapEnergy {
public:
  ArapEnergy(const MeshProjector& projector, const std::vector<ArapTriangle>& triangles, double conformalBlend)
      : projector_(projector), triangles_(triangles), conformalBlend_(conformalBlend) {}

  glm::dvec3 surfaceNormal(const ArapTriangle& t, const MapSamples& map) const {
    const glm::dvec3 n = projector_.normal(map.meshTriangle[t.v[0]]) + projector_.normal(map.meshTriangle[t.v[1]]) +
                         projector_.normal(map.meshTriangle[t.v[2]]);
    const double length = glm::length(n);
    return length > 0.0 ? n / length : glm::dvec3(0, 0, 1);
  }

  // The barrier's normal: smooth normals at the corners, so that a small step changes it little.
  // With surfaceNormal's (M's face normals) a step as short as a thousandth of a triangle can
  // fold it, when a corner walks onto a face turned far from its own.
  // `corners`: cornerNormals(map), once per map rather than once per triangle corner.
  glm::dvec3 barrierNormal(const ArapTriangle& t, const std::vector<glm::dvec3>& corners) const {
    glm::dvec3 n(0.0);
    for (uint32_t v : t.v) n += corners[v];
    const double length = glm::length(n);
    return length > 0.0 ? n / length : glm::dvec3(0, 0, 1);
  }

  // M's smooth unit normal under every grid vertex (zero where M's has no length).
  std::vector<glm::dvec3> cornerNormals(const MapSamples& map) const {
    std::vector<glm::dvec3> unit(map.position.size());
#pragma omp parallel for schedule(static)
    for (std::size_t v = 0; v < unit.size(); ++v) {
      const glm::dvec3 n = projector_.smoothNormal(map.position[v], map.meshTriangle[v]);
      const double length = glm::length(n);
      unit[v] = length > 0.0 ? n / length : glm::dvec3(0.0);
    }
    return unit;
  }

  // Whether triangle t comes under the barrier: its image faces along M and neither singular
  // value of J_T is below minSingular. A nearly degenerate triangle stays out: M's normal there
  // jumps as its corners walk from triangle to triangle, and so would its sign, under any step.
  bool underBarrier(const ArapTriangle& t, const MapSamples& map, const std::vector<glm::dvec3>& corners,
                    double minSingular) const {
    const Jacobian j = jacobianOf(t, map.position);
    const auto [t1, t2] = tangentBasis(barrierNormal(t, corners));
    const double a = glm::dot(t1, j.du), b = glm::dot(t1, j.dv), c = glm::dot(t2, j.du), d = glm::dot(t2, j.dv);
    const double det = a * d - b * c;
    const double half = 0.5 * (a * a + b * b + c * c + d * d);
    const double largest = std::sqrt(half + std::sqrt(std::max(0.0, half * half - det * det)));
    return det > 0.0 && det / largest >= minSingular;
  }

  // Energy of triangle t: A |J - R|^2, or under the barrier A ((1 - b) SD + b C + |J_N|^2),
  // with J_T, J_N J's parts in and across M's tangent plane, b the conformal blend, SD =
  // (|J_T|^2 + |J_T^-1|^2) / 4 - 1 (symmetric Dirichlet: 0 for an isometry) and C =
  // |J_T|^2 / (2 det J_T) - 1 (the angle distortion less 1: 0 for a similarity); both are
  // infinite once J_T degenerates.
  // `corners` (cornerNormals(map)) is read only under the barrier.
  double term(const ArapTriangle& t, const MapSamples& map, const std::vector<glm::dvec3>& corners,
              bool barrier) const {
    const Jacobian j = jacobianOf(t, map.position);
    const glm::dvec3 n = barrier ? barrierNormal(t, corners) : surfaceNormal(t, map);
    if (barrier) {
      const auto [t1, t2] = tangentBasis(n);
      const double a = glm::dot(t1, j.du), b = glm::dot(t1, j.dv), c = glm::dot(t2, j.du), d = glm::dot(t2, j.dv);
      const double det = a * d - b * c;
      if (!(det > 0.0)) return std::numeric_limits<double>::infinity();
      const double frobenius = a * a + b * b + c * c + d * d;
      const double across = glm::dot(n, j.du) * glm::dot(n, j.du) + glm::dot(n, j.dv) * glm::dot(n, j.dv);
      const double isometric = 0.25 * (frobenius + frobenius / (det * det)) - 1.0;
      const double conformal = 0.5 * frobenius / det - 1.0;
      return t.area * ((1.0 - conformalBlend_) * isometric + conformalBlend_ * conformal + across);
    }
    const Jacobian r = nearestTarget(j, n, conformalBlend_);
    const glm::dvec3 du = j.du - r.du, dv = j.dv - r.dv;
    return t.area * (glm::dot(du, du) + glm::dot(dv, dv));
  }

  // The local step. Under the barrier, SLIM's proxy (Rabinovich et al. 2017): with J_T = U S V^T,
  // sum_i W_i (s_i - r_i)^2 whose gradient in S is the energy's: for SD W_i = (s_i + 1)
  // (s_i^2 + 1) / (4 s_i^3) toward r_i = 1, for C W_i = (s_1 + s_2) / (2 s_i^2 s_other) toward
  // r_i = (s_1 + s_2) / 2, the two blended into one weight and target per singular direction;
  // target U diag(r) V^T and metric U diag(W) U^T in the tangent plane, 1 across it.
  LocalFit fit(const ArapTriangle& t, const MapSamples& map, const std::vector<glm::dvec3>& corners,
               bool barrier) const {
    const Jacobian j = jacobianOf(t, map.position);
    const glm::dvec3 n = barrier ? barrierNormal(t, corners) : surfaceNormal(t, map);
    if (!barrier) return {nearestTarget(j, n, conformalBlend_), glm::dmat3(1.0)};
    const auto [t1, t2] = tangentBasis(n);
    Eigen::Matrix2d tangent;
    tangent << glm::dot(t1, j.du), glm::dot(t1, j.dv), glm::dot(t2, j.du), glm::dot(t2, j.dv);
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(tangent, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix2d u = svd.matrixU(), v = svd.matrixV();
    if (u.determinant() < 0.0) {  // det J_T > 0: U and V share their sign; make both rotations
      u.col(1) *= -1.0;
      v.col(1) *= -1.0;
    }
    const Eigen::Vector2d sigma = svd.singularValues();
    const double mean = 0.5 * (sigma[0] + sigma[1]);
    Eigen::Vector2d weight, goal;
    for (int i = 0; i < 2; ++i) {
      const double s = sigma[i], other = sigma[1 - i];
      const double isometric = (1.0 - conformalBlend_) * (s + 1.0) * (s * s + 1.0) / (4.0 * s * s * s);
      const double conformal = conformalBlend_ * mean / (s * s * other);
      weight[i] = isometric + conformal;
      goal[i] = (isometric + conformal * mean) / weight[i];
    }
    const Eigen::Matrix2d target = u * goal.asDiagonal() * v.transpose();
    const Eigen::Matrix2d inPlane = u * weight.asDiagonal() * u.transpose();
    const std::array<glm::dvec3, 2> basis{t1, t2};
    glm::dmat3 metric = glm::outerProduct(n, n);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) metric += inPlane(r, c) * glm::outerProduct(basis[r], basis[c]);
    return {{target(0, 0) * t1 + target(1, 0) * t2, target(0, 1) * t1 + target(1, 1) * t2}, metric};
  }

  // `barrier` (one flag per triangle, or empty for none) as frozen at the iteration's start;
  // `corners`: cornerNormals(map) when there is a barrier. Summed in fixed blocks, in order: the
  // same energy whatever the thread count, so that the steps it accepts (and the few folds a
  // bake ends with) do not depend on the machine.
  double operator()(const MapSamples& map, const std::vector<char>& barrier,
                    const std::vector<glm::dvec3>& corners) const {
    constexpr std::size_t kBlock = 4096;
    std::vector<double> blocks((triangles_.size() + kBlock - 1) / kBlock, 0.0);
    // Most of the line search's trials fold some triangle under the barrier: once one term is
    // infinite, so is the energy, and the other blocks need not be summed.
    std::atomic<bool> infinite{false};
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (infinite.load(std::memory_order_relaxed)) continue;
      for (std::size_t i = b * kBlock; i < std::min(triangles_.size(), (b + 1) * kBlock); ++i) {
        const double e = term(triangles_[i], map, corners, !barrier.empty() && barrier[i]);
        if (std::isinf(e)) {
          infinite.store(true, std::memory_order_relaxed);
          break;
        }
        blocks[b] += e;
      }
    }
    if (infinite.load()) return std::numeric_limits<double>::infinity();
    double energy = 0.0;
    for (double e : blocks) energy += e;
    return energy;
  }

private:
  const MeshProjector& projector_;
  const std::vector<ArapTriangle>& triangles_;
  double conformalBlend_;
};

// A mesh vertex farther than `threshold` from phi's image, held by a spring to the closest
// point of that image (grid triangle `v`, weights `b`): where the relaxation would pull the
// grid off a thin part, the part pulls back.
struct CoverageSpring {
  uint32_t triangle;  // of the grid, whose corners v are
  std::array<uint32_t, 3> v;
  glm::dvec3 b;
  glm::dvec3 target;

  glm::dvec3 residual(const std::vector<glm::dvec3>& x) const {
    return b[0] * x[v[0]] + b[1] * x[v[1]] + b[2] * x[v[2]] - target;
  }
};

// w |sum_k b_k x_k - m|^2 linearised in the tangent moves (unknowns 2v, 2v + 1 along basis[v]):
// Gauss-Newton blocks w b_k b_m T_k^T T_m and gradient w b_k T_k^T r.
void addCoverageTerms(const std::vector<CoverageSpring>& springs, double weight, const std::vector<glm::dvec3>& x,
                      const std::vector<std::array<glm::dvec3, 2>>& basis, Eigen::VectorXd& rhs,
                      detail::BlockAssembly& system) {
  for (const CoverageSpring& c : springs) {
    const glm::dvec3 r = c.residual(x);
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 2; ++row) {
        const int a = int(2 * c.v[k]) + row;
        rhs[a] -= weight * c.b[k] * glm::dot(basis[c.v[k]][row], r);
        for (int m = 0; m < 3; ++m)
          for (int col = 0; col < 2; ++col)
            system.addBlockEntry(c.triangle, ((k * 2 + row) * 3 + m) * 2 + col,
                                 weight * c.b[k] * c.b[m] * glm::dot(basis[c.v[k]][row], basis[c.v[m]][col]));
      }
  }
}

// Where each mesh vertex's nearest point of the image was when it was last searched for (a
// grid triangle and barycentric weights). That same point of the image, wherever the grid has
// moved it since, is no nearer than the nearest one: a vertex still within the threshold of it
// is certainly covered, and is not searched for again. (Bounding instead by the largest move of
// any grid vertex since the last search searches far more often, for one long move anywhere
// defeats it.)
struct SpringSearch {
  std::vector<uint32_t> triangle;  // UINT32_MAX: not searched for yet
  std::vector<glm::dvec3> barycentric;
};

std::vector<CoverageSpring> coverageSprings(const TriangleMesh& mesh, const std::vector<ArapTriangle>& triangles,
                                            const MapSamples& map, double threshold, double scale,
                                            SpringSearch& search) {
  const std::size_t count = mesh.positions.size();
  search.triangle.resize(count, UINT32_MAX);
  search.barycentric.resize(count);
  std::vector<uint8_t> uncertain(count, 0);
  bool anyUncertain = false;
#pragma omp parallel for schedule(static) reduction(|| : anyUncertain)
  for (std::size_t v = 0; v < count; ++v) {
    if (const uint32_t t = search.triangle[v]; t != UINT32_MAX) {
      const auto& corners = triangles[t].v;
      const glm::dvec3& b = search.barycentric[v];
      const glm::dvec3 then = b[0] * map.position[corners[0]] + b[1] * map.position[corners[1]] +
                              b[2] * map.position[corners[2]];
      if (glm::distance(mesh.positions[v], then) < threshold * (1.0 - 1e-9)) continue;  // no spring
    }
    uncertain[v] = 1;
    anyUncertain = true;
  }
  if (!anyUncertain) return {};
  TriangleMesh image;
  image.positions = map.position;
  image.triangles.reserve(triangles.size());
  for (const ArapTriangle& t : triangles) image.triangles.push_back(t.v);
  const SurfaceQuery query(std::move(image), BvhQuality::quick);
  return detail::gatherInParallel<CoverageSpring>(
      count, [&] { return CoherentClosestPoint(query, scale); },
      [&](CoherentClosestPoint& closest, std::size_t v, std::vector<CoverageSpring>& springs) {
        if (!uncertain[v]) return;
        const SurfacePoint onImage = closest(mesh.positions[v]);
        search.triangle[v] = onImage.triangle;
        search.barycentric[v] = onImage.barycentric;
        if (onImage.distance > threshold)
          springs.push_back({onImage.triangle, triangles[onImage.triangle].v, onImage.barycentric, mesh.positions[v]});
      });
}

double meanImageEdge(const std::vector<ArapTriangle>& triangles, const MapSamples& map) {
  double sum = 0.0;
  for (const ArapTriangle& t : triangles) sum += glm::length(map.position[t.v[1]] - map.position[t.v[0]]);
  return triangles.empty() ? 0.0 : sum / double(triangles.size());
}

// Each grid triangle's Gauss-Newton block and gradient, kept between iterations (a fine
// level's are hundreds of megabytes to allocate again).
struct TriangleBlocks {
  std::vector<std::array<double, detail::BlockAssembly::kBlockEntries>> blocks;
  std::vector<std::array<double, 6>> rhs;
};

// A (J(x + T a) - R)^T W (J(x + T a) - R) for each triangle, R and W from the local step at
// the current x: Gauss-Newton blocks A (g_k . g_m) T_k^T W T_m and gradient A T_k^T W (J - R) g_k,
// into `system` and `rhs` (vertex v's tangent move is unknowns 2v, 2v + 1), both cleared first.
void assembleTriangleTerms(const std::vector<ArapTriangle>& triangles, const ArapEnergy& arapEnergy,
                           const MapSamples& map, const std::vector<glm::dvec3>& smoothNormals,
                           const std::vector<char>& barrier, const std::vector<std::array<glm::dvec3, 2>>& basis,
                           TriangleBlocks& assembly, detail::BlockAssembly& system, Eigen::VectorXd& rhs) {
  auto& blocks = assembly.blocks;
  auto& blockRhs = assembly.rhs;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const ArapTriangle& t = triangles[i];
    const Jacobian j = jacobianOf(t, map.position);
    const LocalFit fit = arapEnergy.fit(t, map, smoothNormals, !barrier.empty() && barrier[i]);
    const glm::dvec3 du = j.du - fit.target.du, dv = j.dv - fit.target.dv;
    std::array<std::array<glm::dvec3, 2>, 3> weighted;  // W T_k's columns
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 2; ++row) weighted[k][row] = fit.metric * basis[t.v[k]][row];
    std::size_t e = 0;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 residual = du * t.gradient[k].x + dv * t.gradient[k].y;
      for (int row = 0; row < 2; ++row) {
        blockRhs[i][std::size_t(2 * k + row)] = t.area * glm::dot(weighted[k][row], residual);
        for (int m = 0; m < 3; ++m) {
          const double weight = t.area * glm::dot(t.gradient[k], t.gradient[m]);
          for (int col = 0; col < 2; ++col) blocks[i][e++] = weight * glm::dot(weighted[k][row], basis[t.v[m]][col]);
        }
      }
    }
  }
  system.clear();
  rhs.setZero();
  for (std::size_t i = 0; i < triangles.size(); ++i) {  // in order: the same sums whatever the threads
    system.addBlock(i, blocks[i]);
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 2; ++row) rhs[int(2 * triangles[i].v[k]) + row] -= blockRhs[i][std::size_t(2 * k + row)];
  }
}

// `trial`: `map` with every vertex moved by `length` times its part of `step` in its tangent
// plane and projected back onto M.
void moveAlongSurface(const MapSamples& map, const Eigen::VectorXd& step, double length,
                      const std::vector<std::array<glm::dvec3, 2>>& basis, const MeshProjector& projector,
                      const SurfaceQuery& meshQuery, MapSamples& trial) {
  trial = map;
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < map.position.size(); ++v) {
    const glm::dvec3 move = length * (step[int(2 * v)] * basis[v][0] + step[int(2 * v) + 1] * basis[v][1]);
    const glm::dvec3 target = map.position[v] + move;
    glm::dvec3 projected = projector.project(target, trial.meshTriangle[v]);
    // The walk follows the surface from the old triangle; a long move can leave it stuck in
    // a local minimum, so it is checked against the global closest point.
    if (glm::length(projected - target) > glm::length(move)) {
      if (const auto closest = meshQuery.closestPoint(target)) {
        projected = closest->point;
        trial.meshTriangle[v] = closest->triangle;
      }
    }
    trial.position[v] = projected;
  }
}

// The pins' springs w |x_v - target|^2 linearised in v's tangent moves (unknowns 2v, 2v + 1).
void addPinTerms(const std::vector<uint32_t>& pinned, const std::vector<glm::dvec3>& pinTarget, double pinWeight,
                 const std::vector<glm::dvec3>& x, const std::vector<std::array<glm::dvec3, 2>>& basis,
                 Eigen::VectorXd& rhs, detail::BlockAssembly& system) {
  for (std::size_t p = 0; p < pinned.size(); ++p) {
    const uint32_t v = pinned[p];
    for (int row = 0; row < 2; ++row) {
      rhs[int(2 * v) + row] -= pinWeight * glm::dot(basis[v][row], x[v] - pinTarget[p]);
      system.addDiagonal(int(2 * v) + row, pinWeight);
    }
  }
}

using ConjugateGradient = Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper>;

// The Levenberg-Marquardt step: `system` damped in place (each diagonal entry d becomes
// d + damping d, restored after; a copy of a fine level's system costs tens of megabytes per
// solve), solved by conjugate gradients. Short of converging it is still a descent direction.
Eigen::VectorXd dampedStep(detail::BlockAssembly& system, const Eigen::VectorXd& diagonal, double damping,
                           const Eigen::VectorXd& rhs, ConjugateGradient& iterative) {
  const int unknowns = int(diagonal.size());
  for (int k = 0; k < unknowns; ++k) system.setDiagonal(k, diagonal[k] + damping * diagonal[k]);
  iterative.compute(system.matrix());
  Eigen::VectorXd step = iterative.solve(rhs);
  for (int k = 0; k < unknowns; ++k) system.setDiagonal(k, diagonal[k]);
  return step;
}

// What relaxMap descends besides the grid triangles' ARAP terms: the pins' springs to where the
// patch maps put the stroke samples, the coverage springs that follow the grid, and which
// triangles are under the barrier; energyOf sums them all.
struct RelaxationTerms {
  bool coverage() const { return options.coverageStiffness > 0.0; }

  void findSprings(const MapSamples& map) {
    if (coverage())
      springs = coverageSprings(mesh, triangles, map, options.coverageThreshold * meanImageEdge(triangles, map),
                                meshScale, springSearch);
  }

  // M's smooth normals under a map's grid vertices, which the barrier measures in (none without it).
  std::vector<glm::dvec3> normalsUnder(const MapSamples& m) const {
    return options.injective ? arapEnergy.cornerNormals(m) : std::vector<glm::dvec3>{};
  }

  void findBarrier(const MapSamples& map, const std::vector<glm::dvec3>& smoothNormals) {
    if (!options.injective) return;
    barrier.resize(triangles.size());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < triangles.size(); ++i)
      barrier[i] = arapEnergy.underBarrier(triangles[i], map, smoothNormals, options.barrierMinSingular);
  }

  double energyOf(const MapSamples& m, const std::vector<glm::dvec3>& normals) const {
    double e = arapEnergy(m, barrier, normals);
    for (const CoverageSpring& c : springs) {
      const glm::dvec3 d = c.residual(m.position);
      e += coverageWeight * glm::dot(d, d);
    }
    for (std::size_t p = 0; p < pinned.size(); ++p) {
      const glm::dvec3 d = m.position[pinned[p]] - pinTarget[p];
      e += pinWeight * glm::dot(d, d);
    }
    return e;
  }

  const TriangleMesh& mesh;
  const std::vector<ArapTriangle>& triangles;
  const ArapEnergy& arapEnergy;
  const std::vector<uint32_t>& pinned;
  const RelaxationOptions& options;
  std::vector<glm::dvec3> pinTarget{};
  double pinWeight = 0.0, coverageWeight = 0.0, meshScale = 0.0;
  std::vector<CoverageSpring> springs{};
  SpringSearch springSearch{};
  std::vector<char> barrier{};  // per triangle, under the barrier this iteration (RelaxationOptions::injective)
};

RelaxationTerms relaxationTerms(const TriangleMesh& mesh, const std::vector<ArapTriangle>& triangles,
                                const ArapEnergy& arapEnergy, const MapSamples& map, const std::vector<uint32_t>& pinned,
                                const RelaxationOptions& options) {
  RelaxationTerms terms{mesh, triangles, arapEnergy, pinned, options};
  // Pins are springs, as stiff as the grid's average vertex: hard pins leave their neighbours
  // to fold around them.
  for (uint32_t v : pinned) terms.pinTarget.push_back(map.position[v]);
  double meanVertexStiffness = 0.0;
  for (const ArapTriangle& t : triangles)
    for (int k = 0; k < 3; ++k) meanVertexStiffness += t.area * glm::dot(t.gradient[k], t.gradient[k]);
  const double n = double(map.position.size());
  terms.pinWeight = options.pinStiffness * meanVertexStiffness / n;
  terms.coverageWeight = options.coverageStiffness * meanVertexStiffness / n;
  terms.meshScale = boundingBox(mesh.positions).diagonal();
  return terms;
}

// The Gauss-Newton system on the grid vertices' tangent moves, its storage kept between
// iterations.
struct TangentSystem {
  TangentSystem(const std::vector<ArapTriangle>& triangles, std::size_t vertices, const RelaxationOptions& options)
      : system(int(2 * vertices), cornersOf(triangles)), basis(vertices), rhs(int(2 * vertices)) {
    assembly.blocks.resize(triangles.size());
    assembly.rhs.resize(triangles.size());
    iterative.setMaxIterations(options.cgIterations);
    iterative.setTolerance(options.cgTolerance);
  }

  static std::vector<detail::BlockAssembly::Corners> cornersOf(const std::vector<ArapTriangle>& triangles) {
    std::vector<detail::BlockAssembly::Corners> corners;
    corners.reserve(triangles.size());
    for (const ArapTriangle& t : triangles) corners.push_back(t.v);
    return corners;
  }

  // Every term linearised at `map`, in the tangent planes of M under its vertices.
  void assemble(const RelaxationTerms& terms, const MeshProjector& projector, const MapSamples& map,
                const std::vector<glm::dvec3>& smoothNormals) {
    for (std::size_t v = 0; v < basis.size(); ++v) basis[v] = tangentBasis(projector.normal(map.meshTriangle[v]));
    assembleTriangleTerms(terms.triangles, terms.arapEnergy, map, smoothNormals, terms.barrier, basis, assembly,
                          system, rhs);
    addPinTerms(terms.pinned, terms.pinTarget, terms.pinWeight, map.position, basis, rhs, system);
    addCoverageTerms(terms.springs, terms.coverageWeight, map.position, basis, rhs, system);
  }

  detail::BlockAssembly system;
  TriangleBlocks assembly;
  ConjugateGradient iterative;
  std::vector<std::array<glm::dvec3, 2>> basis;
  Eigen::VectorXd rhs;
};

enum class StepOutcome { refused, accepted, converged };

// One Levenberg-Marquardt iteration on the assembled `solver`: steps damped more and more until
// one lowers the energy (`map` moved there, the damping lowered again) or the damping passes
// its bound.
StepOutcome descend(TangentSystem& solver, const RelaxationTerms& terms, const MeshProjector& projector,
                    const SurfaceQuery& meshQuery, const RelaxationOptions& options, MapSamples& map,
                    MapSamples& trial, double& damping, RelaxationResult& result) {
  const Eigen::VectorXd diagonal = solver.system.matrix().diagonal();
  while (damping <= options.maxDamping) {
    const Eigen::VectorXd step = dampedStep(solver.system, diagonal, damping, solver.rhs, solver.iterative);

    // Under the barrier a step that folds a triangle has infinite energy: it is halved until
    // none folds, before the damping is raised.
    double energy = std::numeric_limits<double>::infinity();
    for (double length = 1.0; !std::isfinite(energy) && length > 1e-3; length *= 0.5) {
      moveAlongSurface(map, step, length, solver.basis, projector, meshQuery, trial);
      energy = terms.energyOf(trial, terms.normalsUnder(trial));
      if (!options.injective) break;
    }
    if (energy < result.energyAfter) {
      const double decrease = (result.energyAfter - energy) / result.energyAfter;
      map = std::move(trial);
      result.energyAfter = energy;
      ++result.iterations;
      damping = std::max(options.initialDamping, damping / 4.0);
      return decrease < options.tolerance ? StepOutcome::converged : StepOutcome::accepted;
    }
    damping *= 4.0;
  }
  return StepOutcome::refused;
}

}  // namespace

RelaxationResult relaxMap(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const GridSurface& grid,
                          MapSamples& map, const std::vector<uint32_t>& pinned, const RelaxationOptions& options) {
  const auto triangles = arapTriangles(grid, map.position);
  const MeshProjector projector(mesh);
  const ArapEnergy arapEnergy(projector, triangles, options.conformalBlend);
  RelaxationTerms terms = relaxationTerms(mesh, triangles, arapEnergy, map, pinned, options);
  RelaxationResult result;
  result.pinned = pinned.size();
  terms.findSprings(map);
  {
    const std::vector<glm::dvec3> smoothNormals = terms.normalsUnder(map);
    terms.findBarrier(map, smoothNormals);  // energyBefore is the same energy as energyAfter
    result.energyBefore = result.energyAfter = terms.energyOf(map, smoothNormals);
  }
  result.flipsBefore = result.flipsAfter = distortionMetrics(mesh, grid, map).flippedElements;
  if (map.position.empty()) return result;

  TangentSystem solver(triangles, map.position.size(), options);
  double damping = options.initialDamping;
  MapSamples trial;
  for (int iteration = 0; iteration < options.maxIterations; ++iteration) {
    const std::vector<glm::dvec3> smoothNormals = terms.normalsUnder(map);
    if (iteration > 0) terms.findBarrier(map, smoothNormals);  // triangles that unfolded come under the barrier
    if (iteration > 0 && terms.coverage()) terms.findSprings(map);  // the springs follow the grid
    if (iteration > 0 && (options.injective || terms.coverage()))
      result.energyAfter = terms.energyOf(map, smoothNormals);
    solver.assemble(terms, projector, map, smoothNormals);
    // refused: no damping makes a step that helps, a local minimum on M
    if (descend(solver, terms, projector, meshQuery, options, map, trial, damping, result) != StepOutcome::accepted)
      break;
  }
  result.flipsAfter = distortionMetrics(mesh, grid, map).flippedElements;
  return result;
}

RelaxationOptions withBarrier(RelaxationOptions options) {
  options.injective = true;
  options.carryThroughPatches = true;
  options.fineIterations = 20;
  options.fineCgIterations = 50;
  return options;
}

}  // namespace cubist
