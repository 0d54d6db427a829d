#include "cubist/baker/map/repair/block_assembly.h"

#include <algorithm>

#include "cubist/engine/error.h"

namespace cubist::detail {

// The pattern is built column by column from each vertex's neighbours (the vertices it shares
// a triangle with, and itself), as setFromTriplets would order it (row indices ascending in each
// column) but without sorting millions of triplets, which took a large share of a fine level's
// relaxation.
BlockAssembly::BlockAssembly(int unknowns, const std::vector<Corners>& triangles)
    : matrix_(unknowns, unknowns), blockSlots_(triangles.size()), diagonalSlots_(std::size_t(unknowns)) {
  CUBIST_ASSERT(unknowns % 2 == 0, "two tangent unknowns per vertex");
  const std::size_t vertices = std::size_t(unknowns) / 2;
  // Each vertex's neighbours, sorted and without repeats, in CSR form.
  std::vector<uint32_t> offsets(vertices + 1, 0);
  for (const Corners& t : triangles)
    for (uint32_t v : t) offsets[v + 1] += 3;
  for (std::size_t v = 0; v < vertices; ++v) offsets[v + 1] += offsets[v];
  std::vector<uint32_t> neighbours(offsets.back());
  std::vector<uint32_t> count(vertices, 0);
  for (const Corners& t : triangles)
    for (uint32_t v : t)
      for (uint32_t u : t) neighbours[offsets[v] + count[v]++] = u;
  for (std::size_t v = 0; v < vertices; ++v) {
    const auto begin = neighbours.begin() + offsets[v], end = begin + count[v];
    std::sort(begin, end);
    count[v] = uint32_t(std::unique(begin, end) - begin);
  }
  // Column 2v + col holds rows 2u and 2u + 1 of each neighbour u of v; a vertex in no triangle
  // has only its diagonal.
  int* outer = matrix_.outerIndexPtr();
  outer[0] = 0;
  for (int c = 0; c < unknowns; ++c) {
    const uint32_t n = count[std::size_t(c) / 2];
    outer[c + 1] = outer[c] + (n == 0 ? 1 : 2 * int(n));
  }
  matrix_.resizeNonZeros(outer[unknowns]);
  int* inner = matrix_.innerIndexPtr();
  for (int c = 0; c < unknowns; ++c) {
    const std::size_t v = std::size_t(c) / 2;
    int* row = inner + outer[c];
    if (count[v] == 0) *row = c;
    for (uint32_t i = 0; i < count[v]; ++i) {
      *row++ = int(2 * neighbours[offsets[v] + i]);
      *row++ = int(2 * neighbours[offsets[v] + i]) + 1;
    }
  }
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros(), 0.0);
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
