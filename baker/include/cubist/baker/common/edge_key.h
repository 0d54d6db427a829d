#pragma once
// One 64-bit key per mesh edge, for hash maps and sorted runs over edges: the two vertex
// indices side by side, the first in the high half (so a key's halves give the edge back).
#include <algorithm>
#include <cstdint>

namespace cubist::detail {

// The edge a -> b, distinct from b -> a: half-edges, or sides of an oriented edge.
inline uint64_t directedEdgeKey(uint32_t a, uint32_t b) { return (uint64_t{a} << 32) | uint64_t{b}; }

// The edge {a, b} whichever way it is walked: the smaller index first.
inline uint64_t undirectedEdgeKey(uint32_t a, uint32_t b) { return directedEdgeKey(std::min(a, b), std::max(a, b)); }

}  // namespace cubist::detail
