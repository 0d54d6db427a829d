// cubist-kitbash recipes (kitbash_recipe.h, docs/kitbash-format.md).
#include "cubist/baker/kitbash/kitbash_recipe.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cubist/engine/error.h"
#include "cubist/engine/versioned_json.h"

namespace cubist {
namespace {

using Json = nlohmann::json;

struct Where {
  const std::string& source;
  std::string part;  // "part 2 ('ears')"
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source + ": " + (part.empty() ? "" : part + ": ") + what);
  }
};

int integer(const Json& value, const std::string& what, const Where& where) {
  if (!value.is_number_integer()) where.fail(what + " must be an integer, got " + value.dump());
  const long long v = value.get<long long>();
  if (std::llabs(v) > (1 << 20)) where.fail(what + " " + value.dump() + " is out of range (at most 2^20)");
  return int(v);
}

glm::ivec3 ivec3(const Json& value, const std::string& what, const Where& where) {
  if (!value.is_array() || value.size() != 3) where.fail(what + " must be three integers, got " + value.dump());
  return {integer(value[0], what, where), integer(value[1], what, where), integer(value[2], what, where)};
}

std::filesystem::path file(const Json& part, const char* field, const std::filesystem::path& folder, const Where& where) {
  const auto it = part.find(field);
  if (it == part.end()) where.fail(std::string("missing field '") + field + "'; give the file's path, relative to the recipe");
  if (!it->is_string() || it->get<std::string>().empty())
    where.fail(std::string("field '") + field + "' must be a path, got " + it->dump());
  return folder / it->get<std::string>();
}

std::array<glm::ivec3, 3> rotation(const Json& value, const Where& where) {
  const std::string what = "'rotation' " + value.dump();
  const std::string quarter = " is not a quarter turn; give three rows of 0, 1 and -1 with one non-zero in each row and "
                              "column and determinant 1 (e.g. [[0,0,1],[0,1,0],[-1,0,0]], a quarter turn about y)";
  if (!value.is_array() || value.size() != 3) where.fail(what + quarter);
  std::array<glm::ivec3, 3> rows;
  for (int r = 0; r < 3; ++r) {
    const Json& row = value[std::size_t(r)];
    if (!row.is_array() || row.size() != 3) where.fail(what + quarter);
    for (int c = 0; c < 3; ++c) {
      const Json& entry = row[std::size_t(c)];
      if (!entry.is_number_integer() || std::llabs(entry.get<long long>()) > 1) where.fail(what + quarter);
      rows[std::size_t(r)][c] = entry.get<int>();
    }
  }
  for (int i = 0; i < 3; ++i) {
    int inRow = 0, inColumn = 0;
    for (int j = 0; j < 3; ++j) {
      inRow += rows[std::size_t(i)][j] != 0;
      inColumn += rows[std::size_t(j)][i] != 0;
    }
    if (inRow != 1 || inColumn != 1) where.fail(what + quarter);
  }
  const glm::ivec3 &a = rows[0], &b = rows[1], &c = rows[2];
  const int det = a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) + a.z * (b.x * c.y - b.y * c.x);
  if (det != 1) where.fail(what + " is a reflection" + quarter.substr(std::string(" is not a quarter turn").size()));
  return rows;
}

KitbashPart parsePart(const Json& json, std::size_t index, const std::filesystem::path& folder, const std::string& source) {
  KitbashPart part;
  part.name = "part " + std::to_string(index + 1);
  Where where{source, part.name};
  if (!json.is_object()) where.fail("must be an object, got " + json.dump());
  if (const auto name = json.find("name"); name != json.end()) {
    if (!name->is_string() || name->get<std::string>().empty())
      where.fail("field 'name' must be a non-empty string, got " + name->dump());
    part.name = name->get<std::string>();
    where.part = "part " + std::to_string(index + 1) + " ('" + part.name + "')";
  }
  part.mesh = file(json, "mesh", folder, where);
  part.polycube = file(json, "polycube", folder, where);
  if (json.contains("strokes") && !json["strokes"].is_null()) part.strokes = file(json, "strokes", folder, where);
  if (const auto cells = json.find("cells"); cells != json.end()) {
    if (cells->is_string() && cells->get<std::string>() == "all") part.allCells = true;
    else if (!cells->is_array()) where.fail("field 'cells' must be \"all\" or a list of [i,j,k], got " + cells->dump());
    else
      for (std::size_t i = 0; i < cells->size(); ++i)
        part.cells.push_back(ivec3((*cells)[i], "cells[" + std::to_string(i) + "]", where));
  }
  if (const auto boxes = json.find("boxes"); boxes != json.end()) {
    if (!boxes->is_array()) where.fail("field 'boxes' must be a list of [[i,j,k],[i,j,k]], got " + boxes->dump());
    for (std::size_t i = 0; i < boxes->size(); ++i) {
      const Json& box = (*boxes)[i];
      const std::string what = "boxes[" + std::to_string(i) + "]";
      if (!box.is_array() || box.size() != 2) where.fail(what + " must be two corner cells [[i,j,k],[i,j,k]], got " + box.dump());
      KitbashBox b{ivec3(box[0], what, where), ivec3(box[1], what, where)};
      if (b.min.x > b.max.x || b.min.y > b.max.y || b.min.z > b.max.z)
        where.fail(what + " " + box.dump() + " is empty; give its lowest cell first");
      part.boxes.push_back(b);
    }
  }
  if (!part.allCells && part.cells.empty() && part.boxes.empty())
    where.fail("keeps no cells; give 'cells' (a list, or \"all\") or 'boxes'");
  if (const auto r = json.find("rotation"); r != json.end()) part.placement.rotation = rotation(*r, where);
  if (const auto s = json.find("scale"); s != json.end()) {
    if (!s->is_number_integer() || s->get<long long>() < 1 || s->get<long long>() > 16)
      where.fail("'scale' " + s->dump() + " is not an integer from 1 to 16; the parts' grids meet square for square only "
                 "at integer scales");
    part.placement.scale = s->get<int>();
  }
  if (const auto t = json.find("translation"); t != json.end()) part.placement.translation = ivec3(*t, "'translation'", where);
  return part;
}

}  // namespace

glm::ivec3 KitbashPlacement::rotate(const glm::ivec3& v) const {
  return {rotation[0].x * v.x + rotation[0].y * v.y + rotation[0].z * v.z,
          rotation[1].x * v.x + rotation[1].y * v.y + rotation[1].z * v.z,
          rotation[2].x * v.x + rotation[2].y * v.y + rotation[2].z * v.z};
}

glm::ivec3 KitbashPlacement::unrotate(const glm::ivec3& v) const {
  return rotation[0] * v.x + rotation[1] * v.y + rotation[2] * v.z;
}

glm::ivec3 KitbashPlacement::apply(const glm::ivec3& q) const { return rotate(q) * scale + translation; }

KitbashRecipe parseKitbashRecipe(std::string_view text, const std::filesystem::path& path) {
  const std::string source = path.string();
  const Json root = parseVersionedJson(text, source, "cubist-kitbash", kKitbashFormatVersion, "kitbash recipe");
  const Where where{source, {}};
  KitbashRecipe recipe;
  recipe.path = path;
  if (const auto levels = root.find("mesh_levels"); levels != root.end()) {
    recipe.meshLevels = integer(*levels, "'mesh_levels'", where);
    if (recipe.meshLevels < 1 || recipe.meshLevels > 5) where.fail("'mesh_levels' must be 1 to 5, got " + levels->dump());
  }
  if (const auto genus = root.find("genus"); genus != root.end()) {
    recipe.genus = integer(*genus, "'genus'", where);
    if (*recipe.genus < 0) where.fail("'genus' must be 0 or more, got " + genus->dump());
  }
  const auto parts = root.find("parts");
  if (parts == root.end() || !parts->is_array() || parts->empty())
    where.fail("field 'parts' must be a non-empty list of parts (see docs/kitbash-format.md)");
  const std::filesystem::path folder = path.parent_path();
  for (std::size_t i = 0; i < parts->size(); ++i) recipe.parts.push_back(parsePart((*parts)[i], i, folder, source));
  for (std::size_t i = 0; i < recipe.parts.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (recipe.parts[i].name == recipe.parts[j].name)
        where.fail("two parts are named '" + recipe.parts[i].name + "'; give each its own name");
  return recipe;
}

KitbashRecipe readKitbashRecipe(const std::filesystem::path& path) {
  return parseKitbashRecipe(readTextFile(path, "cannot open the kitbash recipe; check the path"), path);
}

}  // namespace cubist
