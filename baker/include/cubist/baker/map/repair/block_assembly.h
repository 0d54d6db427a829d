#pragma once
// Internal to the relaxation: a sparse system whose pattern is fixed (the 6 x 6 blocks of the
// grid triangles' two tangent unknowns per corner, and the diagonal), filled each iteration by
// adding into the values in place, for rebuilding it from triplets each Gauss-Newton
// iteration costs more than the solve (and here the blocks are computed in parallel); the
// sums here are taken in the order the triplets were, so the values are the same to the bit.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/SparseCore>

namespace cubist::detail {

class BlockAssembly {
public:
  using Corners = std::array<uint32_t, 3>;  // grid vertices; vertex v's unknowns are 2v, 2v + 1

  BlockAssembly(int unknowns, const std::vector<Corners>& triangles);

  // Block entry e = ((k * 2 + row) * 3 + m) * 2 + col couples corner k's unknown `row` with
  // corner m's unknown `col`.
  static constexpr int kBlockEntries = 36;

  void clear() { std::fill(values_, values_ + nonZeros_, 0.0); }
  void addBlock(std::size_t triangle, const std::array<double, kBlockEntries>& block) {
    const auto& slots = blockSlots_[triangle];
    for (int e = 0; e < kBlockEntries; ++e) values_[slots[std::size_t(e)]] += block[std::size_t(e)];
  }
  // A block between the corners of `triangle` from elsewhere (a coverage spring on it).
  void addBlockEntry(std::size_t triangle, int entry, double value) {
    values_[blockSlots_[triangle][std::size_t(entry)]] += value;
  }
  void addDiagonal(int unknown, double value) { values_[diagonalSlots_[std::size_t(unknown)]] += value; }
  double diagonal(int unknown) const { return values_[diagonalSlots_[std::size_t(unknown)]]; }
  void setDiagonal(int unknown, double value) { values_[diagonalSlots_[std::size_t(unknown)]] = value; }

  const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }

private:
  Eigen::SparseMatrix<double> matrix_;
  double* values_ = nullptr;
  std::size_t nonZeros_ = 0;
  std::vector<std::array<uint32_t, kBlockEntries>> blockSlots_;
  std::vector<uint32_t> diagonalSlots_;
};

}  // namespace cubist::detail
