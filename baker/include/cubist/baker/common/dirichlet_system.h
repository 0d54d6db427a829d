#pragma once
// A sparse linear system over a mesh's free vertices, its fixed vertices (Dirichlet
// conditions) moved to the right-hand side: row i's coefficient a on a fixed vertex j becomes
// -a x_j in b_i. The caller numbers the unknowns and picks the solver (the systems differ:
// symmetric or not, one right-hand side column per coordinate or one solve per coordinate).
//
// Entries are summed in the order they are added (setFromTriplets adds duplicates in order),
// and each fixed value enters b with one multiply and one subtract, so a caller that adds its
// terms in a fixed order gets the same bits on every run.
#include <vector>

#include <Eigen/SparseCore>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace cubist::detail {

class DirichletSystem {
public:
  // `columns`: how many values each vertex has (1 for a scalar field, 2 for uv, 3 for positions).
  DirichletSystem(Eigen::Index unknowns, Eigen::Index columns)
      : unknowns_(unknowns), rhs_(Eigen::MatrixXd::Zero(unknowns, columns)) {}

  void reserve(std::size_t entries) { entries_.reserve(entries); }

  // Coefficient `a` of row `row` on a vertex: into the matrix where the vertex is unknown number
  // `column`; where it is fixed (`column` < 0), -a times its value, fixedValue(), into the
  // right-hand side (fixedValue is called only then).
  template <class FixedValue>
  void add(Eigen::Index row, Eigen::Index column, double a, FixedValue&& fixedValue) {
    if (column >= 0) entries_.emplace_back(row, column, a);
    else moveToRhs(row, a, fixedValue());
  }
  // A coefficient on an unknown, or on the diagonal.
  void add(Eigen::Index row, Eigen::Index column, double a) { entries_.emplace_back(row, column, a); }

  // Row `row`'s term w (x_row - x_j) of a weighted Laplacian: w on the diagonal, -w on j.
  template <class FixedValue>
  void couple(Eigen::Index row, Eigen::Index column, double w, FixedValue&& fixedValue) {
    entries_.emplace_back(row, row, w);
    add(row, column, -w, fixedValue);
  }

  // Coefficient `a` of row `row` on a fixed vertex of value x: -a x into the right-hand side.
  void moveToRhs(Eigen::Index row, double a, double x) { rhs_(row, 0) -= a * x; }
  void moveToRhs(Eigen::Index row, double a, const glm::dvec2& x) {
    rhs_(row, 0) -= a * x.x;
    rhs_(row, 1) -= a * x.y;
  }
  void moveToRhs(Eigen::Index row, double a, const glm::dvec3& x) {
    rhs_(row, 0) -= a * x.x;
    rhs_(row, 1) -= a * x.y;
    rhs_(row, 2) -= a * x.z;
  }

  // The unknowns' matrix (compressed, duplicates summed) and the right-hand side, one column
  // per value.
  Eigen::SparseMatrix<double> matrix() const {
    Eigen::SparseMatrix<double> m(unknowns_, unknowns_);
    m.setFromTriplets(entries_.begin(), entries_.end());
    return m;
  }
  const Eigen::MatrixXd& rhs() const { return rhs_; }

private:
  Eigen::Index unknowns_;
  std::vector<Eigen::Triplet<double>> entries_;
  Eigen::MatrixXd rhs_;
};

}  // namespace cubist::detail
