// A hand-made polycube fitted onto its mesh (polycube_fit.h).
#include "cubist/baker/polycube/polycube_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

struct AreaMoments {
  double area = 0.0;
  glm::dvec3 centroid{0.0};
};

AreaMoments areaMoments(const TriangleMesh& mesh) {
  AreaMoments m;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
    m.area += area;
    m.centroid += area * (a + b + c) / 3.0;
  }
  CUBIST_ASSERT(m.area > 0.0, "a surface to fit has area");
  m.centroid /= m.area;
  return m;
}

std::vector<glm::dvec3> transformed(const std::vector<glm::dvec3>& points, double scale, const glm::dmat3& rotation,
                                    const glm::dvec3& translation) {
  std::vector<glm::dvec3> out;
  out.reserve(points.size());
  for (const glm::dvec3& p : points) out.push_back(scale * (rotation * p) + translation);
  return out;
}

// The similarity taking `from` nearest to `to` in least squares (Umeyama 1991).
void umeyama(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to, double& scale,
             glm::dmat3& rotation, glm::dvec3& translation) {
  const std::size_t n = from.size();
  glm::dvec3 mf(0.0), mt(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    mf += from[i];
    mt += to[i];
  }
  mf /= double(n);
  mt /= double(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double variance = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 f = from[i] - mf, t = to[i] - mt;
    covariance += Eigen::Vector3d(t.x, t.y, t.z) * Eigen::Vector3d(f.x, f.y, f.z).transpose();
    variance += glm::dot(f, f);
  }
  covariance /= double(n);
  variance /= double(n);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2, 2) = -1.0;
  const Eigen::Matrix3d r = svd.matrixU() * s * svd.matrixV().transpose();
  const Eigen::Vector3d sigma = svd.singularValues();
  scale = (sigma(0) * s(0, 0) + sigma(1) * s(1, 1) + sigma(2) * s(2, 2)) / variance;
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) rotation[c][row] = r(row, c);
  translation = mt - scale * (rotation * mf);
}

// The 24 rotations that take the axes to the axes, the identity first.
std::vector<glm::dmat3> axisRotations() {
  std::vector<glm::dmat3> out{glm::dmat3(1.0)};
  const std::array<std::array<int, 3>, 6> permutations{{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& p : permutations)
    for (int signs = 0; signs < 8; ++signs) {
      glm::dmat3 r(0.0);
      for (int c = 0; c < 3; ++c) r[c][p[std::size_t(c)]] = (signs >> c & 1) ? -1.0 : 1.0;
      if (glm::determinant(r) < 0.0 || r == glm::dmat3(1.0)) continue;
      out.push_back(r);
    }
  return out;
}

// Mean distance both ways between the surface `positions` (on `triangles`) and M.
double meanDistanceBothWays(const std::vector<glm::dvec3>& positions, const TriangleMesh& triangles,
                            const SurfaceQuery& onMesh, const TriangleMesh& mesh) {
  const SurfaceQuery onPolycube(TriangleMesh{positions, triangles.triangles}, BvhQuality::quick);
  double sum = 0.0;
  for (const glm::dvec3& p : positions) sum += onMesh.closestPoint(p)->distance;
  double back = 0.0;
  for (const glm::dvec3& m : mesh.positions) back += onPolycube.closestPoint(m)->distance;
  return 0.5 * (sum / double(positions.size()) + back / double(mesh.positions.size()));
}

// The similarity: the best of the axis rotations from the moments, then closest points both ways.
void fitSimilarity(const TriangleMesh& refined, const TriangleMesh& mesh, const SurfaceQuery& onMesh,
                   const PolycubeFitOptions& options, PolycubeFit& fit) {
  const AreaMoments p = areaMoments(refined), m = areaMoments(mesh);
  const double scale0 = std::sqrt(m.area / p.area);
  double bestDistance = 0.0;
  for (const glm::dmat3& r : axisRotations()) {
    const glm::dvec3 t = m.centroid - scale0 * (r * p.centroid);
    const double d = meanDistanceBothWays(transformed(refined.positions, scale0, r, t), refined, onMesh, mesh);
    const bool identity = r == glm::dmat3(1.0);
    if (identity || d < options.rotationPreference * bestDistance) {
      bestDistance = d;
      fit.rotation = r;
      fit.scale = scale0;
      fit.translation = t;
    }
  }
  for (int iteration = 0; iteration < options.rigidIterations; ++iteration) {
    const std::vector<glm::dvec3> now = transformed(refined.positions, fit.scale, fit.rotation, fit.translation);
    const SurfaceQuery onPolycube(TriangleMesh{now, refined.triangles}, BvhQuality::quick);
    std::vector<glm::dvec3> from, to;
    for (std::size_t i = 0; i < now.size(); ++i) {
      from.push_back(refined.positions[i]);
      to.push_back(onMesh.closestPoint(now[i])->point);
    }
    for (const glm::dvec3& q : mesh.positions) {
      const SurfacePoint c = *onPolycube.closestPoint(q);
      const auto& t = refined.triangles[c.triangle];
      from.push_back(c.barycentric[0] * refined.positions[t[0]] + c.barycentric[1] * refined.positions[t[1]] +
                     c.barycentric[2] * refined.positions[t[2]]);
      to.push_back(q);
    }
    umeyama(from, to, fit.scale, fit.rotation, fit.translation);
  }
}

// L^T L for the uniform Laplacian L of the refined surface: the smoothness of a displacement.
Eigen::SparseMatrix<double> bendingMatrix(const TriangleMesh& refined) {
  const std::size_t n = refined.positions.size();
  std::vector<std::vector<uint32_t>> neighbours(n);
  for (const auto& t : refined.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      if (std::find(neighbours[a].begin(), neighbours[a].end(), b) == neighbours[a].end()) {
        neighbours[a].push_back(b);
        neighbours[b].push_back(a);
      }
    }
  std::vector<Eigen::Triplet<double>> laplacianTriplets;
  for (std::size_t i = 0; i < n; ++i) {
    laplacianTriplets.emplace_back(int(i), int(i), 1.0);
    for (uint32_t j : neighbours[i]) laplacianTriplets.emplace_back(int(i), int(j), -1.0 / double(neighbours[i].size()));
  }
  const int size = static_cast<int>(n);
  Eigen::SparseMatrix<double> laplacian(size, size);
  laplacian.setFromTriplets(laplacianTriplets.begin(), laplacianTriplets.end());
  return laplacian.transpose() * laplacian;
}

// One non-rigid iteration: closest points both ways against the bending of the displacement from
// where the surface is, so that P's surface slides onto M as a whole rather than each vertex
// jumping to its nearest point. M's vertices weigh as much in all as P's.
void nonRigidIteration(const TriangleMesh& refined, const TriangleMesh& mesh, const SurfaceQuery& onMesh,
                       const Eigen::SparseMatrix<double>& bending, double stiffness, std::vector<glm::dvec3>& x) {
  const std::size_t n = refined.positions.size();
  const int size = static_cast<int>(n);
  const double backWeight = double(n) / double(mesh.positions.size());
  const SurfaceQuery onPolycube(TriangleMesh{x, refined.triangles}, BvhQuality::quick);
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, 3);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 c = onMesh.closestPoint(x[i])->point;
    triplets.emplace_back(int(i), int(i), 1.0);
    for (int d = 0; d < 3; ++d) rhs(int(i), d) += c[d];
  }
  for (const glm::dvec3& q : mesh.positions) {
    const SurfacePoint c = *onPolycube.closestPoint(q);
    const auto& t = refined.triangles[c.triangle];
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b)
        triplets.emplace_back(int(t[std::size_t(a)]), int(t[std::size_t(b)]), backWeight * c.barycentric[a] * c.barycentric[b]);
      for (int d = 0; d < 3; ++d) rhs(int(t[std::size_t(a)]), d) += backWeight * c.barycentric[a] * q[d];
    }
  }
  Eigen::SparseMatrix<double> data(size, size);
  data.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::MatrixXd current(size, 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) current(int(i), d) = x[i][d];
  const Eigen::SparseMatrix<double> system = data + stiffness * bending;
  rhs += stiffness * (bending * current);
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  CUBIST_ASSERT(solver.info() == Eigen::Success, "the fit's system is positive definite");
  const Eigen::MatrixXd solved = solver.solve(rhs);
  for (std::size_t i = 0; i < n; ++i) x[i] = {solved(int(i), 0), solved(int(i), 1), solved(int(i), 2)};
}

}  // namespace

PolycubeFit fitPolycubeToMesh(const TriangleMesh& polycubeTriangles, const TriangleMesh& mesh,
                              const PolycubeFitOptions& options) {
  PolycubeFit fit;
  const TriangleMesh refined = refineTriangles(polycubeTriangles, options.refinement);
  const SurfaceQuery onMesh(mesh);
  fitSimilarity(refined, mesh, onMesh, options, fit);
  fit.refined = refined;
  fit.fitted = refined;
  fit.fitted.positions = transformed(refined.positions, fit.scale, fit.rotation, fit.translation);
  fit.meanDistanceRigid = meanDistanceBothWays(fit.fitted.positions, refined, onMesh, mesh);

  const Eigen::SparseMatrix<double> bending = bendingMatrix(refined);
  const int steps = std::max(1, options.nonRigidSteps);
  for (int step = 0; step < steps; ++step) {
    const double fraction = steps == 1 ? 1.0 : double(step) / double(steps - 1);
    const double stiffness = options.stiffnessFirst * std::pow(options.stiffnessLast / options.stiffnessFirst, fraction);
    for (int iteration = 0; iteration < options.iterationsPerStep; ++iteration)
      nonRigidIteration(refined, mesh, onMesh, bending, stiffness, fit.fitted.positions);
  }
  fit.meanDistance = meanDistanceBothWays(fit.fitted.positions, refined, onMesh, mesh);
  return fit;
}

}  // namespace cubist
