#pragma once
// A kit-bashing recipe (docs/kitbash-format.md; paper section 4.1): the parts of polycube-mapped
// models that make a new one, each with the cells of its polycube it keeps and where those go in
// the new polycube. Only the file is checked here; what needs the parts' polycubes (cells that
// exist, placed cells that overlap or touch along an edge) is checked by the assembly.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace cubist {

inline constexpr int kKitbashFormatVersion = 1;

// Where a part's lattice goes in the new polycube's: a lattice point q of the part's polycube
// goes to scale * rotation * q + translation. Integers throughout, so that the parts' squares
// (and their S_n grids) meet vertex for vertex.
struct KitbashPlacement {
  std::array<glm::ivec3, 3> rotation{glm::ivec3(1, 0, 0), glm::ivec3(0, 1, 0), glm::ivec3(0, 0, 1)};  // rows
  int scale = 1;
  glm::ivec3 translation{0};
  glm::ivec3 apply(const glm::ivec3& q) const;  // a lattice point
  glm::ivec3 rotate(const glm::ivec3& v) const;
  glm::ivec3 unrotate(const glm::ivec3& v) const;  // the transpose
};

struct KitbashBox {
  glm::ivec3 min{0}, max{0};  // cells min..max, both included
};

struct KitbashPart {
  std::string name;  // for messages and the report; "part N" when the file gives none
  std::filesystem::path mesh, polycube;  // resolved against the recipe's folder
  std::optional<std::filesystem::path> strokes;
  bool allCells = false;  // "cells": "all"
  std::vector<glm::ivec3> cells;
  std::vector<KitbashBox> boxes;
  KitbashPlacement placement;
};

struct KitbashRecipe {
  std::filesystem::path path;
  // M' is the new polycube's surface refined 2^meshLevels times per square, each vertex placed
  // on its part's mesh through that part's map (docs/design/kitbash.md).
  int meshLevels = 3;
  std::optional<int> genus;  // the new polycube's; default: the sum of the kept pieces' genera
  std::vector<KitbashPart> parts;
};

// Throws InputError, one line naming the file, the part and the field, for bad JSON, an unknown
// format or version, a part without a mesh or polycube or with no cells, a rotation that is not
// a quarter turn (rows of 0 and +-1, one non-zero in each row and column, determinant 1), a scale
// that is not a positive integer, or a translation that is not three integers.
KitbashRecipe readKitbashRecipe(const std::filesystem::path& path);
KitbashRecipe parseKitbashRecipe(std::string_view json, const std::filesystem::path& path);

}  // namespace cubist
