#pragma once
// The automatic polycube's voxel lattice (auto_polycube.cpp, glued_parts.cpp): filled cells on
// a lattice with an empty border at least one cell wide, in the frame of a Polycube.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/common.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <glm/vector_relational.hpp>

namespace cubist {

struct Voxels {
  glm::ivec3 dims{0};
  std::vector<uint8_t> filled;

  std::size_t index(const glm::ivec3& c) const { return (std::size_t(c.z) * std::size_t(dims.y) + std::size_t(c.y)) * std::size_t(dims.x) + std::size_t(c.x); }
  bool inside(const glm::ivec3& c) const { return glm::all(glm::greaterThanEqual(c, glm::ivec3(0))) && glm::all(glm::lessThan(c, dims)); }
  bool at(const glm::ivec3& c) const { return inside(c) && filled[index(c)] != 0; }
  glm::ivec3 cell(std::size_t i) const {
    const int x = int(i % std::size_t(dims.x)), y = int((i / std::size_t(dims.x)) % std::size_t(dims.y));
    return {x, y, int(i / (std::size_t(dims.x) * std::size_t(dims.y)))};
  }
};

// Where the lattice lies: cell c spans origin + rotation * ((c + [0, 1]^3) * cellSize).
struct LatticeFrame {
  glm::dvec3 origin{0.0};
  double cellSize = 1.0;
  glm::dmat3 rotation{1.0};
  int baseSplit = 1;  // Polycube::baseSplit of the polycubes made on this lattice

  glm::dvec3 local(const glm::dvec3& p) const { return glm::transpose(rotation) * (p - origin) / cellSize; }  // in cells
  glm::dvec3 world(const glm::dvec3& cells) const { return origin + rotation * (cells * cellSize); }
  // The cell p lies in, kept off the empty border.
  glm::ivec3 cellOf(const Voxels& v, const glm::dvec3& p) const {
    return glm::clamp(glm::ivec3(glm::floor(local(p))), glm::ivec3(1), v.dims - 2);
  }
};

// The face-connected pieces of a 2 x 2 x 2 block of cells from `corner`, filled and empty apart
// (cells b and b ^ (1 << axis) are face neighbours). Where either state has more than one, the
// surface is non-manifold at the block's centre vertex or along one of its edges.
struct BlockPieces {
  std::array<glm::ivec3, 8> cells;
  std::array<bool, 8> full;
  std::array<int, 8> label;    // piece of each cell, numbered per state
  std::array<int, 2> pieces;   // [0] empty pieces, [1] filled pieces
  bool split() const { return pieces[0] > 1 || pieces[1] > 1; }
};
BlockPieces blockPieces(const Voxels& v, const glm::ivec3& corner);

inline constexpr std::array<glm::ivec3, 6> kFaceSteps = {glm::ivec3(1, 0, 0), glm::ivec3(-1, 0, 0), glm::ivec3(0, 1, 0),
                                                         glm::ivec3(0, -1, 0), glm::ivec3(0, 0, 1), glm::ivec3(0, 0, -1)};

}  // namespace cubist
