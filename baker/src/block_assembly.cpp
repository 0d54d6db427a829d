#include "block_assembly.h"

#include <algorithm>

#include "cubist/engine/error.h"

namespace cubist::detail {

BlockAssembly::BlockAssembly(int unknowns, const std::vector<Corners>& triangles)
    : matrix_(unknowns, unknowns), blockSlots_(triangles.size()), diagonalSlots_(std::size_t(unknowns)) {
  std::vector<Eigen::Triplet<double>> pattern;
  pattern.reserve(triangles.size() * kBlockEntries + std::size_t(unknowns));
  for (const Corners& t : triangles)
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 2; ++row)
        for (int m = 0; m < 3; ++m)
          for (int col = 0; col < 2; ++col) pattern.emplace_back(int(2 * t[k]) + row, int(2 * t[m]) + col, 0.0);
  for (int k = 0; k < unknowns; ++k) pattern.emplace_back(k, k, 0.0);
  matrix_.setFromTriplets(pattern.begin(), pattern.end());
  matrix_.makeCompressed();
  values_ = matrix_.valuePtr();
  nonZeros_ = std::size_t(matrix_.nonZeros());
  // Column-major: entry (r, c) is at the position of r among column c's row indices.
  const auto slotOf = [&](int r, int c) {
    const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[c];
    const int* end = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[c + 1];
    const int* found = std::lower_bound(begin, end, r);
    CUBIST_ASSERT(found != end && *found == r, "every block entry is in the pattern");
    return uint32_t(found - matrix_.innerIndexPtr());
  };
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Corners& t = triangles[i];
    int e = 0;
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 2; ++row)
        for (int m = 0; m < 3; ++m)
          for (int col = 0; col < 2; ++col)
            blockSlots_[i][std::size_t(e++)] = slotOf(int(2 * t[k]) + row, int(2 * t[m]) + col);
  }
  for (int k = 0; k < unknowns; ++k) diagonalSlots_[std::size_t(k)] = slotOf(k, k);
}

}  // namespace cubist::detail
