#include "cubist/engine/polycube.h"
#include "cubist/engine/versioned_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "cubist/engine/error.h"

namespace cubist {
namespace {

using Json = nlohmann::json;

struct IVec3Hash {
  std::size_t operator()(const glm::ivec3& v) const {
    // Coordinates are bounded (kPolycubeMaxCellCoordinate * 16 < 2^25), so the packing into
    // 64 bits is collision-free; the multiply spreads it over the table.
    const uint64_t packed = (static_cast<uint64_t>(static_cast<uint32_t>(v.x) & 0x1FFFFFu) << 42) |
                            (static_cast<uint64_t>(static_cast<uint32_t>(v.y) & 0x1FFFFFu) << 21) |
                            static_cast<uint64_t>(static_cast<uint32_t>(v.z) & 0x1FFFFFu);
    return static_cast<std::size_t>(packed * 0x9E3779B97F4A7C15ull ^ (packed >> 29));
  }
};
using CellSet = std::unordered_set<glm::ivec3, IVec3Hash>;

std::string cellName(const glm::ivec3& c) {
  std::ostringstream out;  // (not operator+ on a literal: GCC 12 warns wrongly on that, -Wrestrict)
  out << '[' << c.x << ',' << c.y << ',' << c.z << ']';
  return out.str();
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

glm::ivec3 unitAxis(int dim) {
  glm::ivec3 e(0);
  e[dim] = 1;
  return e;
}

// ---- JSON -------------------------------------------------------------------------------

const Json& requireField(const Json& root, const char* field, const std::string& source) {
  const auto it = root.find(field);
  if (it == root.end()) fail(source, std::string("missing field '") + field + "'; add it (see docs/polycube-format.md)");
  return *it;
}

double parseNumber(const Json& value, const std::string& what, const std::string& source) {
  if (!value.is_number()) fail(source, what + " must be a number, got " + value.dump());
  const double d = value.get<double>();
  if (!std::isfinite(d)) fail(source, what + " must be a finite number");
  return d;
}

glm::ivec3 parseCell(const Json& value, std::size_t index, const std::string& source,
                     const std::string& field = "cells") {
  const std::string what = field + "[" + std::to_string(index) + "]";
  if (!value.is_array() || value.size() != 3)
    fail(source, "field '" + what + "' must be an array of 3 integers, got " + value.dump());
  glm::ivec3 cell(0);
  for (int d = 0; d < 3; ++d) {
    const Json& c = value[static_cast<std::size_t>(d)];
    if (!c.is_number_integer())
      fail(source, "field '" + what + "' must be an array of 3 integers, got " + value.dump());
    const long long v = c.get<long long>();
    if (v < -kPolycubeMaxCellCoordinate || v > kPolycubeMaxCellCoordinate)
      fail(source, "field '" + what + "' has coordinate " + std::to_string(v) + " outside ±" +
                       std::to_string(kPolycubeMaxCellCoordinate) + "; move the cells nearer 0 and adjust 'origin'");
    cell[d] = static_cast<int>(v);
  }
  return cell;
}

// ---- manifold checks ----------------------------------------------------------------------

// Around every lattice edge there are 4 cells; two filled ones on a diagonal with the other two
// empty put 4 surface faces on one edge.
void checkEdges(const Polycube& p, const CellSet& filled, const std::string& source) {
  for (const glm::ivec3& cell : p.cells) {
    for (int axis = 0; axis < 3; ++axis) {
      const glm::ivec3 u = unitAxis((axis + 1) % 3), v = unitAxis((axis + 2) % 3);
      for (int s = 0; s < 2; ++s) {
        for (int t = 0; t < 2; ++t) {
          const glm::ivec3 edge = cell + s * u + t * v;  // the edge's lattice start point
          auto at = [&](int a, int b) { return edge + (a - 1) * u + (b - 1) * v; };
          const bool f00 = filled.count(at(0, 0)), f11 = filled.count(at(1, 1));
          const bool f01 = filled.count(at(0, 1)), f10 = filled.count(at(1, 0));
          glm::ivec3 a, b, c, d;
          if (f00 && f11 && !f01 && !f10) {
            a = at(0, 0), b = at(1, 1), c = at(1, 0), d = at(0, 1);
          } else if (f01 && f10 && !f00 && !f11) {
            a = at(0, 1), b = at(1, 0), c = at(0, 0), d = at(1, 1);
          } else {
            continue;
          }
          fail(source, "cells " + cellName(a) + " and " + cellName(b) +
                           " touch only along an edge, so the polycube surface is not a manifold; fill " +
                           cellName(c) + " or " + cellName(d) + ", or remove one of them");
        }
      }
    }
  }
}

// Around every lattice vertex there are 8 cells (bit d of the index = offset along axis d).
// The surface faces at the vertex form its link; a manifold needs a single cycle. Once the
// edges are manifold, the only failures are two opposite cells filled with the other six empty
// (a corner contact) or the reverse (two empty cells meeting at a corner).
void checkVertices(const Polycube& p, const CellSet& filled, const std::string& source) {
  for (const glm::ivec3& cell : p.cells) {
    for (int corner = 0; corner < 8; ++corner) {
      const glm::ivec3 vertex = cell + glm::ivec3(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
      auto blockCell = [&](int bits) {
        return vertex + glm::ivec3((bits & 1) - 1, ((bits >> 1) & 1) - 1, ((bits >> 2) & 1) - 1);
      };
      int filledMask = 0;
      for (int bits = 0; bits < 8; ++bits)
        if (filled.count(blockCell(bits))) filledMask |= 1 << bits;
      const int count = __builtin_popcount(static_cast<unsigned>(filledMask));
      if (count != 2 && count != 6) continue;
      const int pattern = count == 2 ? filledMask : (~filledMask & 0xFF);
      int first = __builtin_ctz(static_cast<unsigned>(pattern));
      if (pattern != ((1 << first) | (1 << (first ^ 7)))) continue;  // not an opposite pair
      const glm::ivec3 a = blockCell(first), b = blockCell(first ^ 7);
      if (count == 2) {
        // Fill a face-connected path between them: flip the x bit, then the y bit.
        const glm::ivec3 c = blockCell(first ^ 1), d = blockCell(first ^ 3);
        fail(source, "cells " + cellName(a) + " and " + cellName(b) +
                         " touch only at a corner, so the polycube surface is not a manifold; fill " +
                         cellName(c) + " and " + cellName(d) + ", or remove one of them");
      }
      fail(source, "empty cells " + cellName(a) + " and " + cellName(b) +
                       " meet only at a corner, so the polycube surface is not a manifold; fill " +
                       cellName(a) + " or " + cellName(b));
    }
  }
}

void checkConnected(const Polycube& p, const CellSet& filled, const std::string& source) {
  CellSet reached{p.cells.front()};
  std::vector<glm::ivec3> stack{p.cells.front()};
  while (!stack.empty()) {
    const glm::ivec3 c = stack.back();
    stack.pop_back();
    for (int a = 0; a < 6; ++a) {
      const glm::ivec3 n = c + (a % 2 == 0 ? 1 : -1) * unitAxis(a / 2);
      if (filled.count(n) && reached.insert(n).second) stack.push_back(n);
    }
  }
  if (reached.size() == p.cells.size()) return;
  for (const glm::ivec3& c : p.cells)
    if (!reached.count(c))
      fail(source, "cell " + cellName(c) + " is not face-connected to cell " + cellName(p.cells.front()) +
                       ", so the polycube has more than one piece; connect the pieces through shared faces or remove the extra ones");
}

// ---- surface ------------------------------------------------------------------------------

struct SurfaceBuilder {
  const Polycube& polycube;
  PolycubeSurface surface;
  std::unordered_map<glm::ivec3, uint32_t, IVec3Hash> vertexOfLattice;

  uint32_t vertex(const glm::ivec3& lattice) {
    const auto [it, inserted] =
        vertexOfLattice.try_emplace(lattice, static_cast<uint32_t>(surface.mesh.positions.size()));
    if (inserted)
      surface.mesh.positions.push_back(polycube.origin + polycube.rotation * (polycube.cellSize * glm::dvec3(lattice) /
                                                                              static_cast<double>(polycube.baseSplit)));
    return it->second;
  }

  // A square with outward axis `axis` on `cell`, split k x k. Tangents (u, v) with u x v equal
  // to the outward normal make the quads counter-clockwise seen from outside.
  void addSquare(const glm::ivec3& cell, int axis) {
    const int dim = axis / 2, k = polycube.baseSplit;
    const bool positive = axis % 2 == 0;
    glm::ivec3 u = unitAxis((dim + 1) % 3), v = unitAxis((dim + 2) % 3);
    if (!positive) std::swap(u, v);
    const glm::ivec3 base = k * (cell + (positive ? unitAxis(dim) : glm::ivec3(0)));
    const auto square = static_cast<uint32_t>(surface.squareAxis.size());
    surface.squareAxis.push_back(static_cast<uint8_t>(axis));
    surface.squareCell.push_back(cell);
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < k; ++i) {
        const glm::ivec3 l = base + i * u + j * v;
        surface.mesh.quads.push_back({vertex(l), vertex(l + u), vertex(l + u + v), vertex(l + v)});
        surface.quadSquare.push_back(square);
      }
    }
  }
};

uint32_t findRoot(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Checks that the surface is one piece (an enclosed empty cavity makes a second one) and
// returns the genus from V - E + F, asserting that every edge has exactly two quads.
int surfaceGenus(const PolycubeSurface& s, const std::string& source) {
  const QuadMesh& m = s.mesh;
  std::vector<uint32_t> parent(m.positions.size());
  for (uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  std::unordered_map<uint64_t, int> edgeUses;
  for (const auto& q : m.quads) {
    for (int e = 0; e < 4; ++e) {
      const uint32_t a = q[static_cast<std::size_t>(e)], b = q[static_cast<std::size_t>((e + 1) % 4)];
      ++edgeUses[(static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b)];
      parent[findRoot(parent, a)] = findRoot(parent, b);
    }
  }
  for (const auto& [edge, uses] : edgeUses) CUBIST_ASSERT(uses == 2, "polycube surface edge not shared by two quads");
  const uint32_t outer = findRoot(parent, m.quads.front()[0]);
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    if (findRoot(parent, m.quads[q][0]) == outer) continue;
    const uint32_t square = s.quadSquare[q];
    const int axis = s.squareAxis[square];
    const glm::ivec3 empty = s.squareCell[square] + (axis % 2 == 0 ? 1 : -1) * unitAxis(axis / 2);
    fail(source, "the cells enclose an empty cavity (around empty cell " + cellName(empty) +
                     "), so the polycube surface has more than one piece; fill the cavity");
  }
  return genusFromEuler(eulerCharacteristic(m.positions.size(), edgeUses.size(), m.quads.size()), 1);
}

void parseRotation(const Json& root, const std::string& source, Polycube& p) {
  if (const auto it = root.find("rotation"); it != root.end()) {
    const std::string expected = "field 'rotation' must be 3 rows of 3 numbers (a rotation matrix), got ";
    if (!it->is_array() || it->size() != 3) fail(source, expected + it->dump());
    for (int row = 0; row < 3; ++row) {
      const Json& r = (*it)[static_cast<std::size_t>(row)];
      if (!r.is_array() || r.size() != 3) fail(source, expected + it->dump());
      for (int col = 0; col < 3; ++col)  // glm is column-major: [col][row]
        p.rotation[col][row] = parseNumber(r[static_cast<std::size_t>(col)], "field 'rotation'", source);
    }
    const glm::dmat3 product = glm::transpose(p.rotation) * p.rotation;
    double error = std::abs(glm::determinant(p.rotation) - 1.0);
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row) error = std::max(error, std::abs(product[col][row] - (col == row ? 1.0 : 0.0)));
    if (error > 1e-6)
      fail(source, "field 'rotation' is not a rotation (orthonormal rows, determinant +1; off by " +
                       std::to_string(error) + "); fix it or leave it out for an axis-aligned polycube");
  }
}

// `seen`: the polycube's cells.
void parseUnsimplified(const Json& root, const std::string& source, const CellSet& seen, Polycube& p) {
  if (const auto it = root.find("unsimplified"); it != root.end()) {
    if (!it->is_object())
      fail(source, "field 'unsimplified' must be an object with 'add_cells' and 'remove_cells', got " + it->dump());
    CellSet listed;
    const auto cellList = [&](const char* name, bool inCells) {
      std::vector<glm::ivec3> list;
      const std::string field = std::string("unsimplified.") + name;
      const Json& value = requireField(*it, name, source);
      if (!value.is_array()) fail(source, "field '" + field + "' must be an array of [i,j,k] cells, got " + value.dump());
      for (std::size_t i = 0; i < value.size(); ++i) {
        const glm::ivec3 cell = parseCell(value[i], i, source, field);
        if (seen.count(cell) != (inCells ? 1u : 0u))
          fail(source, "cell " + cellName(cell) + " in '" + field + "' is " + (inCells ? "not" : "already") +
                           " one of the polycube's cells; fix 'unsimplified' or remove it to map this polycube directly");
        if (!listed.insert(cell).second)
          fail(source, "cell " + cellName(cell) + " is listed more than once in 'unsimplified'; remove the duplicate");
        list.push_back(cell);
      }
      return list;
    };
    p.unsimplifiedAdd = cellList("add_cells", false);
    p.unsimplifiedRemove = cellList("remove_cells", true);
    if (p.unsimplifiedRemove.size() >= p.cells.size() + p.unsimplifiedAdd.size())
      fail(source, "field 'unsimplified' removes every cell; fix it or remove it to map this polycube directly");
  }
}

}  // namespace

Polycube parsePolycube(std::string_view text, const std::string& source) {
  const Json root = parseVersionedJson(text, source, "cubist-polycube", kPolycubeFormatVersion, "polycube");
  Polycube p;
  p.cellSize = parseNumber(requireField(root, "cell_size", source), "field 'cell_size'", source);
  if (p.cellSize <= 0.0) fail(source, "field 'cell_size' must be greater than 0, got " + root["cell_size"].dump());
  const Json& origin = requireField(root, "origin", source);
  if (!origin.is_array() || origin.size() != 3)
    fail(source, "field 'origin' must be an array of 3 numbers, got " + origin.dump());
  for (int d = 0; d < 3; ++d)
    p.origin[d] = parseNumber(origin[static_cast<std::size_t>(d)], "field 'origin'", source);

  parseRotation(root, source, p);

  const Json& cells = requireField(root, "cells", source);
  if (!cells.is_array()) fail(source, "field 'cells' must be an array of [i,j,k] cells, got " + cells.dump());
  if (cells.empty()) fail(source, "field 'cells' is empty; a polycube needs at least one cell");
  CellSet seen;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const glm::ivec3 cell = parseCell(cells[i], i, source);
    if (!seen.insert(cell).second)
      fail(source, "cell " + cellName(cell) + " is listed more than once (again at cells[" + std::to_string(i) +
                       "]); remove the duplicate");
    p.cells.push_back(cell);
  }

  if (const auto it = root.find("automatic"); it != root.end()) {
    if (!it->is_boolean()) fail(source, "field 'automatic' must be true or false, got " + it->dump());
    p.automatic = it->get<bool>();
  }
  if (const auto it = root.find("base_split"); it != root.end()) {
    if (!it->is_number_integer()) fail(source, "field 'base_split' must be an integer, got " + it->dump());
    const long long k = it->get<long long>();
    if (k < 1 || k > kPolycubeMaxBaseSplit)
      fail(source, "field 'base_split' is " + std::to_string(k) + ", must be between 1 and " +
                       std::to_string(kPolycubeMaxBaseSplit));
    p.baseSplit = static_cast<int>(k);
  }

  parseUnsimplified(root, source, seen, p);
  return p;
}

bool hasUnsimplified(const Polycube& polycube) {
  return !polycube.unsimplifiedAdd.empty() || !polycube.unsimplifiedRemove.empty();
}

Polycube unsimplifiedPolycube(const Polycube& polycube) {
  Polycube unsimplified = polycube;
  unsimplified.unsimplifiedAdd.clear();
  unsimplified.unsimplifiedRemove.clear();
  const CellSet removed(polycube.unsimplifiedRemove.begin(), polycube.unsimplifiedRemove.end());
  std::erase_if(unsimplified.cells, [&](const glm::ivec3& c) { return removed.count(c) != 0; });
  unsimplified.cells.insert(unsimplified.cells.end(), polycube.unsimplifiedAdd.begin(), polycube.unsimplifiedAdd.end());
  // In the voxels' order (z, then y, then x), as the automatic polycube lists its cells: the
  // map made on it is the one the unsimplified automatic bake makes.
  std::sort(unsimplified.cells.begin(), unsimplified.cells.end(), [](const glm::ivec3& a, const glm::ivec3& b) {
    return std::tie(a.z, a.y, a.x) < std::tie(b.z, b.y, b.x);
  });
  return unsimplified;
}

Polycube readPolycube(const std::filesystem::path& path) {
  return parsePolycube(readTextFile(path, "cannot open the polycube file; check the path"), path.string());
}

PolycubeSurface buildPolycubeSurface(const Polycube& polycube, const std::string& source) {
  CUBIST_ASSERT(!polycube.cells.empty() && polycube.baseSplit >= 1, "polycube not validated");
  const CellSet filled(polycube.cells.begin(), polycube.cells.end());
  CUBIST_ASSERT(filled.size() == polycube.cells.size(), "duplicate polycube cells");
  checkEdges(polycube, filled, source);
  checkVertices(polycube, filled, source);
  checkConnected(polycube, filled, source);

  SurfaceBuilder builder{polycube, {}, {}};
  for (const glm::ivec3& cell : polycube.cells)
    for (int axis = 0; axis < 6; ++axis)
      if (!filled.count(cell + (axis % 2 == 0 ? 1 : -1) * unitAxis(axis / 2))) builder.addSquare(cell, axis);
  builder.surface.genus = surfaceGenus(builder.surface, source);
  return std::move(builder.surface);
}

TriangleMesh triangulate(const QuadMesh& quads) {
  TriangleMesh mesh;
  mesh.positions = quads.positions;
  mesh.triangles.reserve(2 * quads.quads.size());
  for (const auto& q : quads.quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

}  // namespace cubist
