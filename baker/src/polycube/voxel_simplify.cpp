#include "cubist/baker/polycube/voxel_simplify.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace cubist {
namespace {

// |valence - 4| of the lattice vertex at the centre of the 2 x 2 x 2 block from `corner`: its
// valence is the number of the block's twelve inner faces between a filled and an empty cell.
int vertexIrregularity(const Voxels& v, const glm::ivec3& corner) {
  std::array<bool, 8> full{};
  for (int b = 0; b < 8; ++b) full[std::size_t(b)] = v.at(corner + glm::ivec3(b & 1, (b >> 1) & 1, (b >> 2) & 1));
  int valence = 0;
  for (int b = 0; b < 8; ++b)
    for (int axis = 0; axis < 3; ++axis)
      if ((b & (1 << axis)) == 0 && full[std::size_t(b)] != full[std::size_t(b | (1 << axis))]) ++valence;
  return valence == 0 ? 0 : std::abs(valence - 4);
}

// The eight blocks that hold cell c, as their lowest corners.
std::array<glm::ivec3, 8> blocksAround(const glm::ivec3& c) {
  std::array<glm::ivec3, 8> corners;
  for (int b = 0; b < 8; ++b) corners[std::size_t(b)] = c - glm::ivec3(b & 1, (b >> 1) & 1, (b >> 2) & 1);
  return corners;
}

int irregularityAround(const Voxels& v, const glm::ivec3& c) {
  int sum = 0;
  for (const glm::ivec3& corner : blocksAround(c)) sum += vertexIrregularity(v, corner);
  return sum;
}

bool blocksAroundManifold(const Voxels& v, const glm::ivec3& c) {
  for (const glm::ivec3& corner : blocksAround(c))
    if (blockPieces(v, corner).split()) return false;
  return true;
}

// Whether changing c's state keeps the topology of the filled cells (26-connected) and of the
// empty ones (6-connected): Bertrand and Malandain's T26 = T6 = 1 on its 3 x 3 x 3 neighbourhood.
bool simplePoint(const Voxels& v, const glm::ivec3& c) {
  std::array<bool, 27> full{};
  std::array<int, 27> order{};  // |dx| + |dy| + |dz|
  for (int i = 0; i < 27; ++i) {
    const glm::ivec3 d(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
    full[std::size_t(i)] = v.at(c + d);
    order[std::size_t(i)] = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
  }
  const auto adjacent = [](int a, int b, bool faceOnly) {
    const glm::ivec3 da(a % 3, (a / 3) % 3, a / 9), db(b % 3, (b / 3) % 3, b / 9);
    const glm::ivec3 d = glm::abs(da - db);
    const int sum = d.x + d.y + d.z;
    return faceOnly ? sum == 1 : (sum > 0 && d.x <= 1 && d.y <= 1 && d.z <= 1);
  };
  // Components among the cells `member` accepts, counting those that `counts` accepts a cell of.
  const auto components = [&](auto member, bool faceOnly, auto counts) {
    std::array<bool, 27> seen{};
    int found = 0;
    for (int s = 0; s < 27; ++s) {
      if (!member(s) || seen[std::size_t(s)]) continue;
      bool counted = false;
      std::array<int, 27> stack{s};
      int top = 1;
      seen[std::size_t(s)] = true;
      while (top > 0) {
        const int a = stack[std::size_t(--top)];
        counted = counted || counts(a);
        for (int b = 0; b < 27; ++b)
          if (member(b) && !seen[std::size_t(b)] && adjacent(a, b, faceOnly)) {
            seen[std::size_t(b)] = true;
            stack[std::size_t(top++)] = b;
          }
      }
      if (counted) ++found;
    }
    return found;
  };
  const int filled26 = components([&](int i) { return i != 13 && full[std::size_t(i)]; }, false, [](int) { return true; });
  if (filled26 != 1) return false;
  const int empty6 = components([&](int i) { return i != 13 && order[std::size_t(i)] <= 2 && !full[std::size_t(i)]; }, true,
                                [&](int i) { return order[std::size_t(i)] == 1; });
  return empty6 == 1;
}

bool onBorder(const Voxels& v, const glm::ivec3& c) {
  return glm::any(glm::equal(c, glm::ivec3(0))) || glm::any(glm::equal(c, v.dims - 1));
}

bool onSurface(const Voxels& v, const glm::ivec3& c) {
  const bool full = v.at(c);
  for (const glm::ivec3& step : kFaceSteps)
    if (v.at(c + step) != full) return true;
  return false;
}

// Whether every cell within one of c that holds a vertex of M still has a filled cell within one.
bool verticesCovered(const Voxels& v, const std::vector<uint8_t>& vertexCells, const glm::ivec3& c) {
  for (int i = 0; i < 27; ++i) {
    const glm::ivec3 y = c + glm::ivec3(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
    if (!v.inside(y) || !vertexCells[v.index(y)]) continue;
    bool covered = false;
    for (int j = 0; j < 27 && !covered; ++j) covered = v.at(y + glm::ivec3(j % 3 - 1, (j / 3) % 3 - 1, j / 9 - 1));
    if (!covered) return false;
  }
  return true;
}

// The change in irregularity that flipping c makes, or 0 where a constraint forbids it (c is
// left flipped back either way).
int flipGain(Voxels& v, const std::vector<uint8_t>& vertexCells, const glm::ivec3& c) {
  const std::size_t i = v.index(c);
  const int before = irregularityAround(v, c);
  v.filled[i] ^= 1;
  int gain = before - irregularityAround(v, c);
  if (gain > 0 && !blocksAroundManifold(v, c)) gain = 0;
  if (gain > 0 && !v.filled[i] && !verticesCovered(v, vertexCells, c)) gain = 0;
  v.filled[i] ^= 1;
  if (gain > 0 && !simplePoint(v, c)) gain = 0;
  return gain;
}

}  // namespace

long latticeIrregularity(const Voxels& v) {
  long sum = 0;
  for (int z = -1; z < v.dims.z; ++z)
    for (int y = -1; y < v.dims.y; ++y)
      for (int x = -1; x < v.dims.x; ++x) sum += vertexIrregularity(v, glm::ivec3(x, y, z));
  return sum;
}

VoxelSimplifyResult simplifyVoxels(Voxels& v, const std::vector<float>& occupancy, const std::vector<uint8_t>& vertexCells,
                                   const VoxelSimplifyOptions& options) {
  VoxelSimplifyResult result;
  result.irregularityBefore = result.irregularityAfter = latticeIrregularity(v);
  if (options.occupancyTolerance <= 0.0) return result;
  // Cells far from half full keep their state, also those filled far outside M to reach a thin part.
  const auto ambiguous = [&](std::size_t i) { return std::abs(double(occupancy[i]) - 0.5) <= options.occupancyTolerance; };
  std::vector<uint8_t> changed(v.filled.size(), 0);
  std::vector<std::pair<int, std::size_t>> candidates;  // (-gain, cell): the largest gain first
  for (int pass = 0; pass < options.maxPasses; ++pass) {
    candidates.clear();
    for (std::size_t i = 0; i < v.filled.size(); ++i) {
      const glm::ivec3 c = v.cell(i);
      if (changed[i] || onBorder(v, c) || !ambiguous(i) || !onSurface(v, c)) continue;
      if (const int gain = flipGain(v, vertexCells, c); gain > 0) candidates.push_back({-gain, i});
    }
    if (candidates.empty()) break;
    std::sort(candidates.begin(), candidates.end());
    std::size_t flips = 0;
    for (const auto& [negativeGain, i] : candidates) {
      const glm::ivec3 c = v.cell(i);
      // Earlier flips in this pass may have changed what this one gains.
      if (flipGain(v, vertexCells, c) <= 0) continue;
      v.filled[i] ^= 1;
      changed[i] = 1;
      ++(v.filled[i] ? result.filledCells : result.emptiedCells);
      ++flips;
    }
    if (flips == 0) break;
  }
  result.irregularityAfter = latticeIrregularity(v);
  return result;
}

}  // namespace cubist
