#pragma once
// Disjoint sets over 0..n-1 with path halving; the segmentation's pieces and patches.
#include <cstdint>
#include <numeric>
#include <vector>

namespace cubist::detail {

class UnionFind {
public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) { parent_[find(a)] = find(b); }

private:
  std::vector<uint32_t> parent_;
};

}  // namespace cubist::detail
