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
// the artist's correspondences; hard pins made their neighbours fold.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Dense>
#include <omp.h>
#include <glm/geometric.hpp>

#include "cubist/baker/polycube_map.h"
#include "cubist/baker/surface_query.h"
#include "cubist/engine/error.h"
#include "mesh_projector.h"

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

// `quadScale` (optional) multiplies the global scale per grid quad: see RelaxationOptions.
std::vector<ArapTriangle> arapTriangles(const GridSurface& grid, const std::vector<glm::dvec3>& image,
                                        const std::vector<double>& quadScale) {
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
  for (std::size_t quad = 0; quad < grid.domain.quads.size(); ++quad) {
    const auto& q = grid.domain.quads[quad];
    const double scale = globalScale * (quadScale.empty() ? 1.0 : quadScale[quad]);
    for (const auto& t : {std::array<uint32_t, 3>{q[0], q[1], q[2]}, std::array<uint32_t, 3>{q[0], q[2], q[3]}}) {
      const glm::dvec3 e1 = P[t[1]] - P[t[0]], e2 = P[t[2]] - P[t[0]];
      const glm::dvec3 x = glm::normalize(e1);
      const glm::dvec3 y = glm::normalize(e2 - glm::dot(e2, x) * x);
      const double u1 = scale * glm::dot(e1, x), u2 = scale * glm::dot(e2, x), v2 = scale * glm::dot(e2, y);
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

class ArapEnergy {
public:
  ArapEnergy(const MeshProjector& projector, const std::vector<ArapTriangle>& triangles, double conformalBlend)
      : projector_(projector), triangles_(triangles), conformalBlend_(conformalBlend) {}

  Jacobian target(const ArapTriangle& t, const Jacobian& j, const MapSamples& map) const {
    return nearestTarget(j, surfaceNormal(t, map), conformalBlend_);
  }

  glm::dvec3 surfaceNormal(const ArapTriangle& t, const MapSamples& map) const {
    const glm::dvec3 n = projector_.normal(map.meshTriangle[t.v[0]]) + projector_.normal(map.meshTriangle[t.v[1]]) +
                         projector_.normal(map.meshTriangle[t.v[2]]);
    const double length = glm::length(n);
    return length > 0.0 ? n / length : glm::dvec3(0, 0, 1);
  }

  double operator()(const MapSamples& map) const {
    double energy = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : energy)
    for (std::size_t i = 0; i < triangles_.size(); ++i) {
      const ArapTriangle& t = triangles_[i];
      const Jacobian j = jacobianOf(t, map.position);
      const Jacobian r = target(t, j, map);
      const glm::dvec3 du = j.du - r.du, dv = j.dv - r.dv;
      energy += t.area * (glm::dot(du, du) + glm::dot(dv, dv));
    }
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
                      std::vector<Eigen::Triplet<double>>& entries) {
  for (const CoverageSpring& c : springs) {
    const glm::dvec3 r = c.residual(x);
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 2; ++row) {
        const int a = int(2 * c.v[k]) + row;
        rhs[a] -= weight * c.b[k] * glm::dot(basis[c.v[k]][row], r);
        for (int m = 0; m < 3; ++m)
          for (int col = 0; col < 2; ++col)
            entries.emplace_back(a, int(2 * c.v[m]) + col,
                                 weight * c.b[k] * c.b[m] * glm::dot(basis[c.v[k]][row], basis[c.v[m]][col]));
      }
  }
}

std::vector<CoverageSpring> coverageSprings(const TriangleMesh& mesh, const std::vector<ArapTriangle>& triangles,
                                            const MapSamples& map, double threshold, double scale) {
  TriangleMesh image;
  image.positions = map.position;
  image.triangles.reserve(triangles.size());
  for (const ArapTriangle& t : triangles) image.triangles.push_back(t.v);
  const SurfaceQuery query(std::move(image), BvhQuality::quick);
  std::vector<std::vector<CoverageSpring>> perThread(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    CoherentClosestPoint closest(query, scale);
    auto& springs = perThread[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const SurfacePoint onImage = closest(mesh.positions[v]);
      if (onImage.distance > threshold)
        springs.push_back({triangles[onImage.triangle].v, onImage.barycentric, mesh.positions[v]});
    }
  }
  std::vector<CoverageSpring> springs;
  for (const auto& part : perThread) springs.insert(springs.end(), part.begin(), part.end());
  return springs;
}

double meanImageEdge(const std::vector<ArapTriangle>& triangles, const MapSamples& map) {
  double sum = 0.0;
  for (const ArapTriangle& t : triangles) sum += glm::length(map.position[t.v[1]] - map.position[t.v[0]]);
  return triangles.empty() ? 0.0 : sum / double(triangles.size());
}

}  // namespace

RelaxationResult relaxMap(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const GridSurface& grid,
                          MapSamples& map, const std::vector<uint32_t>& pinned, const RelaxationOptions& options,
                          const std::vector<double>& quadScale) {
  const std::size_t n = map.position.size();
  const auto triangles = arapTriangles(grid, map.position, quadScale);
  const int unknowns = int(2 * n);  // vertex v's tangent move is (2v, 2v + 1)
  const auto unknown = [](std::size_t v) { return int(2 * v); };
  // Pins are springs to where the patch maps put the stroke samples, as stiff as the grid's
  // average vertex: hard pins leave their neighbours to fold around them.
  std::vector<glm::dvec3> pinTarget;
  for (uint32_t v : pinned) pinTarget.push_back(map.position[v]);
  double meanVertexStiffness = 0.0;
  for (const ArapTriangle& t : triangles)
    for (int k = 0; k < 3; ++k) meanVertexStiffness += t.area * glm::dot(t.gradient[k], t.gradient[k]);
  const double pinWeight = options.pinStiffness * meanVertexStiffness / double(n);

  const MeshProjector projector(mesh);
  const ArapEnergy arapEnergy(projector, triangles, options.conformalBlend);
  const double coverageWeight = options.coverageStiffness * meanVertexStiffness / double(n);
  const double meshScale = boundingBox(mesh.positions).diagonal();
  std::vector<CoverageSpring> springs;
  const auto findSprings = [&] {
    if (options.coverageStiffness > 0.0)
      springs = coverageSprings(mesh, triangles, map, options.coverageThreshold * meanImageEdge(triangles, map),
                                meshScale);
  };
  const auto energyOf = [&](const MapSamples& m) {
    double e = arapEnergy(m);
    for (const CoverageSpring& c : springs) {
      const glm::dvec3 d = c.residual(m.position);
      e += coverageWeight * glm::dot(d, d);
    }
    for (std::size_t p = 0; p < pinned.size(); ++p) {
      const glm::dvec3 d = m.position[pinned[p]] - pinTarget[p];
      e += pinWeight * glm::dot(d, d);
    }
    return e;
  };
  RelaxationResult result;
  result.pinned = pinned.size();
  findSprings();
  result.energyBefore = result.energyAfter = energyOf(map);
  result.flipsBefore = result.flipsAfter = distortionMetrics(mesh, grid, map).flippedElements;
  if (unknowns == 0) return result;

  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(triangles.size() * 36 + std::size_t(unknowns));
  Eigen::SparseMatrix<double> system(unknowns, unknowns);
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> iterative;
  iterative.setMaxIterations(options.cgIterations);
  iterative.setTolerance(options.cgTolerance);
  std::vector<std::array<glm::dvec3, 2>> basis(n);
  Eigen::VectorXd rhs(unknowns);
  double damping = options.initialDamping;
  MapSamples trial;
  for (int iteration = 0; iteration < options.maxIterations; ++iteration) {
    if (iteration > 0 && options.coverageStiffness > 0.0) {  // the springs follow the grid
      findSprings();
      result.energyAfter = energyOf(map);
    }
    for (std::size_t v = 0; v < n; ++v) basis[v] = tangentBasis(projector.normal(map.meshTriangle[v]));
    entries.clear();
    rhs.setZero();
    // A |J(x + T a) - R|^2 for each triangle, R from the local step at the current x:
    // Gauss-Newton blocks A (g_k . g_m) T_k^T T_m and gradient A T_k^T (J - R) g_k.
    for (const ArapTriangle& t : triangles) {
      const Jacobian j = jacobianOf(t, map.position);
      const Jacobian r = arapEnergy.target(t, j, map);
      const glm::dvec3 du = j.du - r.du, dv = j.dv - r.dv;
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = t.v[k];
        const glm::dvec3 residual = du * t.gradient[k].x + dv * t.gradient[k].y;
        for (int row = 0; row < 2; ++row) {
          rhs[unknown(a) + row] -= t.area * glm::dot(basis[a][row], residual);
          for (int m = 0; m < 3; ++m) {
            const uint32_t b = t.v[m];
            const double weight = t.area * glm::dot(t.gradient[k], t.gradient[m]);
            for (int col = 0; col < 2; ++col)
              entries.emplace_back(unknown(a) + row, unknown(b) + col, weight * glm::dot(basis[a][row], basis[b][col]));
          }
        }
      }
    }
    for (std::size_t p = 0; p < pinned.size(); ++p) {
      const uint32_t v = pinned[p];
      for (int row = 0; row < 2; ++row) {
        rhs[unknown(v) + row] -= pinWeight * glm::dot(basis[v][row], map.position[v] - pinTarget[p]);
        entries.emplace_back(unknown(v) + row, unknown(v) + row, pinWeight);
      }
    }
    addCoverageTerms(springs, coverageWeight, map.position, basis, rhs, entries);
    system.setFromTriplets(entries.begin(), entries.end());
    const Eigen::VectorXd diagonal = system.diagonal();
    bool accepted = false;
    while (!accepted && damping <= options.maxDamping) {
      Eigen::SparseMatrix<double> damped = system;
      for (int k = 0; k < unknowns; ++k) damped.coeffRef(k, k) += damping * diagonal[k];
      iterative.compute(damped);
      const Eigen::VectorXd step = iterative.solve(rhs);  // short of converging, still a descent direction

      trial = map;
#pragma omp parallel for schedule(static)
      for (std::size_t v = 0; v < n; ++v) {
        const glm::dvec3 move = step[unknown(v)] * basis[v][0] + step[unknown(v) + 1] * basis[v][1];
        const glm::dvec3 target = map.position[v] + move;
        glm::dvec3 projected = projector.project(target, trial.meshTriangle[v]);
        // The walk follows the surface from the old triangle; a long move can leave it stuck in a
        // local minimum, so it is checked against the global closest point.
        if (glm::length(projected - target) > glm::length(move)) {
          if (const auto closest = meshQuery.closestPoint(target)) {
            projected = closest->point;
            trial.meshTriangle[v] = closest->triangle;
          }
        }
        trial.position[v] = projected;
      }
      const double energy = energyOf(trial);
      if (energy < result.energyAfter) {
        const double decrease = (result.energyAfter - energy) / result.energyAfter;
        map = std::move(trial);
        result.energyAfter = energy;
        ++result.iterations;
        damping = std::max(options.initialDamping, damping / 4.0);
        accepted = true;
        if (decrease < options.tolerance) iteration = options.maxIterations;
      } else {
        damping *= 4.0;
      }
    }
    if (!accepted) break;  // no damping makes a step that helps: a local minimum on M
  }
  result.flipsAfter = distortionMetrics(mesh, grid, map).flippedElements;
  return result;
}

std::vector<uint32_t> nearestGridVertices(const GridSurface& grid, const std::vector<glm::dvec3>& points) {
  std::vector<uint32_t> nearest;
  const auto& P = grid.domain.positions;
  for (const glm::dvec3& p : points) {
    uint32_t best = 0;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (uint32_t v = 0; v < P.size(); ++v) {
      const double d = glm::dot(P[v] - p, P[v] - p);
      if (d < bestDistance) bestDistance = d, best = v;
    }
    nearest.push_back(best);
  }
  std::sort(nearest.begin(), nearest.end());
  nearest.erase(std::unique(nearest.begin(), nearest.end()), nearest.end());
  return nearest;
}

}  // namespace cubist
