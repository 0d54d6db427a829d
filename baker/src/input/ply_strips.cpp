// PLY with triangle strips (ply_strips.h): a header parser and readers for the three
// encodings, feeding the same polygon soup the OpenMesh readers fill.
#include "cubist/baker/input/ply_strips.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <istream>
#include <limits>
#include <sstream>
#include <string>

#include "cubist/engine/error.h"

namespace cubist {

namespace {

using mesh_checks::PolygonSoup;

enum class Encoding { Ascii, LittleEndian, BigEndian };
enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct Property {
  std::string name;
  bool list = false;
  Scalar countType = Scalar::UInt8;  // lists only
  Scalar type = Scalar::Float32;     // the value, or a list's items
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
};

[[noreturn]] void damaged(const std::filesystem::path& path, const std::string& why) {
  throw InputError("cannot read mesh '" + path.string() + "': " + why + "; export it again as OBJ, PLY, OFF or STL");
}

bool scalarNamed(const std::string& name, Scalar& out) {
  static const std::pair<const char*, Scalar> kNames[] = {
      {"char", Scalar::Int8},     {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},  {"uint8", Scalar::UInt8},
      {"short", Scalar::Int16},   {"int16", Scalar::Int16},     {"ushort", Scalar::UInt16}, {"uint16", Scalar::UInt16},
      {"int", Scalar::Int32},     {"int32", Scalar::Int32},     {"uint", Scalar::UInt32},  {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64}, {"float64", Scalar::Float64}};
  for (const auto& [text, scalar] : kNames)
    if (name == text) {
      out = scalar;
      return true;
    }
  return false;
}

std::size_t sizeOf(Scalar s) {
  switch (s) {
    case Scalar::Int8: case Scalar::UInt8: return 1;
    case Scalar::Int16: case Scalar::UInt16: return 2;
    case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 0;
}

// Reads the header up to and including "end_header\n"; `in` is left at the first data byte.
// Returns false when the file does not start like a PLY header.
bool readHeader(std::istream& in, Header& header, const std::filesystem::path* path) {
  std::string line;
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "ply") return false;
  bool formatSeen = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") return formatSeen;
    auto bad = [&](const std::string& why) -> bool {
      if (path) damaged(*path, "PLY header line '" + line + "': " + why);
      return false;
    };
    if (keyword == "format") {
      std::string name;
      words >> name;
      if (name == "ascii") header.encoding = Encoding::Ascii;
      else if (name == "binary_little_endian") header.encoding = Encoding::LittleEndian;
      else if (name == "binary_big_endian") header.encoding = Encoding::BigEndian;
      else return bad("unknown format");
      formatSeen = true;
    } else if (keyword == "element") {
      Element element;
      long long count = -1;
      words >> element.name >> count;
      if (!words || count < 0) return bad("an element needs a name and a count");
      element.count = static_cast<std::size_t>(count);
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) return bad("a property before any element");
      Property property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string countType, itemType;
        words >> countType >> itemType >> property.name;
        property.list = true;
        if (!scalarNamed(countType, property.countType) || !scalarNamed(itemType, property.type))
          return bad("unknown list types");
      } else {
        words >> property.name;
        if (!scalarNamed(type, property.type)) return bad("unknown type '" + type + "'");
      }
      if (property.name.empty()) return bad("a property needs a name");
      header.elements.back().properties.push_back(std::move(property));
    } else {
      return bad("unknown keyword '" + keyword + "'");
    }
  }
  return false;
}

// One value source per encoding, read as double (every index and coordinate a PLY file
// holds fits a double exactly, except 64-bit floats, which stay what they are).
class ValueReader {
public:
  ValueReader(std::istream& in, Encoding encoding, const std::filesystem::path& path)
      : in_(in), encoding_(encoding), path_(path) {}

  double read(Scalar type) {
    if (encoding_ == Encoding::Ascii) {
      std::string token;
      if (!(in_ >> token)) damaged(path_, "the file ends before its last element");
      const char* begin = token.c_str();
      char* end = nullptr;
      const double value = std::strtod(begin, &end);
      if (end == begin || *end != '\0') damaged(path_, "'" + token + "' is not a number");
      return value;
    }
    unsigned char bytes[8];
    const std::size_t size = sizeOf(type);
    if (!in_.read(reinterpret_cast<char*>(bytes), static_cast<std::streamsize>(size)))
      damaged(path_, "the file ends before its last element");
    const bool swap = (encoding_ == Encoding::BigEndian) != (std::endian::native == std::endian::big);
    if (swap)
      for (std::size_t i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
    switch (type) {
      case Scalar::Int8: return static_cast<int8_t>(bytes[0]);
      case Scalar::UInt8: return bytes[0];
      case Scalar::Int16: return load<int16_t>(bytes);
      case Scalar::UInt16: return load<uint16_t>(bytes);
      case Scalar::Int32: return load<int32_t>(bytes);
      case Scalar::UInt32: return load<uint32_t>(bytes);
      case Scalar::Float32: return load<float>(bytes);
      case Scalar::Float64: return load<double>(bytes);
    }
    return 0.0;
  }

  std::size_t readCount(Scalar type) {
    const double count = read(type);
    if (!(count >= 0.0) || count != std::floor(count) || count > 1e9) damaged(path_, "a list has a bad length");
    return static_cast<std::size_t>(count);
  }

private:
  template <typename T>
  static double load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }

  std::istream& in_;
  Encoding encoding_;
  const std::filesystem::path& path_;
};

int propertyIndex(const Element& element, const char* name) {
  for (std::size_t i = 0; i < element.properties.size(); ++i)
    if (element.properties[i].name == name) return static_cast<int>(i);
  return -1;
}

// The properties of an element the reader uses: a vertex's coordinates and colour, a face's or a
// strip's index list.
struct Columns {
  bool isVertex = false, isFace = false, isStrips = false;
  int x = -1, y = -1, z = -1, red = -1, green = -1, blue = -1, indices = -1;
};

Columns columnsOf(const Element& element, bool verticesRead, const std::filesystem::path& path) {
  Columns c;
  c.isVertex = element.name == "vertex";
  c.isFace = element.name == "face";
  c.isStrips = element.name == "tristrips";
  if (c.isVertex) {
    c.x = propertyIndex(element, "x"), c.y = propertyIndex(element, "y"), c.z = propertyIndex(element, "z");
    if (c.x < 0 || c.y < 0 || c.z < 0) damaged(path, "the vertex element has no x, y and z");
    c.red = propertyIndex(element, "red"), c.green = propertyIndex(element, "green"),
    c.blue = propertyIndex(element, "blue");
  } else if (c.isFace || c.isStrips) {
    c.indices = propertyIndex(element, "vertex_indices");
    if (c.indices < 0) c.indices = propertyIndex(element, "vertex_index");
    if (c.indices < 0 || !element.properties[static_cast<std::size_t>(c.indices)].list)
      damaged(path, "the " + element.name + " element has no vertex_indices list");
    if (!verticesRead) damaged(path, "the " + element.name + " element comes before the vertices");
  }
  return c;
}

// One item of an element: its index list into `list`; a vertex's coordinates into `position` and
// its colour's grey into `grey` (left as it is where the vertex has no full colour).
void readItem(ValueReader& values, const Element& element, const Columns& c, const std::filesystem::path& path,
              std::vector<long long>& list, glm::dvec3* position, float* grey) {
  double rgb[3] = {0.0, 0.0, 0.0};
  int rgbSeen = 0;
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const Property& property = element.properties[p];
    const int pi = static_cast<int>(p);
    if (property.list) {
      const std::size_t n = values.readCount(property.countType);
      if (pi != c.indices) {
        for (std::size_t k = 0; k < n; ++k) values.read(property.type);
        continue;
      }
      list.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const double value = values.read(property.type);
        if (value != std::floor(value)) damaged(path, "a vertex index is not a whole number");
        list[k] = static_cast<long long>(value);
      }
      continue;
    }
    const double value = values.read(property.type);
    if (!c.isVertex) continue;
    if (pi == c.x) position->x = value;
    else if (pi == c.y) position->y = value;
    else if (pi == c.z) position->z = value;
    else if (pi == c.red || pi == c.green || pi == c.blue) {
      const bool integer = property.type != Scalar::Float32 && property.type != Scalar::Float64;
      rgb[pi == c.red ? 0 : (pi == c.green ? 1 : 2)] = integer ? value / 255.0 : value;
      ++rgbSeen;
    }
  }
  if (c.isVertex && grey && rgbSeen == 3) *grey = static_cast<float>(std::clamp((rgb[0] + rgb[1] + rgb[2]) / 3.0, 0.0, 1.0));
}

// Every index must name a vertex; the vertex element comes first in every file we read.
void checkIndex(long long index, std::size_t vertexCount, const std::string& owner, const std::filesystem::path& path) {
  if (index < 0 || static_cast<std::size_t>(index) >= vertexCount)
    throw InputError("mesh '" + path.string() + "': " + owner + " uses vertex index " + std::to_string(index) +
                     " but the file has " + std::to_string(vertexCount) + " vertices (numbered from 0); export it again");
}

void addFace(PolygonSoup& soup, std::initializer_list<uint32_t> corners) {
  for (uint32_t v : corners) soup.indices.push_back(v);
  soup.faceStart.push_back(static_cast<uint32_t>(soup.indices.size()));
}

// Runs between -1 markers are strips; triangle i of a run alternates its winding.
void appendStrips(const std::vector<long long>& list, std::size_t item, std::size_t vertexCount,
                  const PlyStripOptions& options, const std::filesystem::path& path, PolygonSoup& soup) {
  std::size_t start = 0;
  for (std::size_t k = 0; k <= list.size(); ++k) {
    if (k < list.size() && list[k] != -1) {
      checkIndex(list[k], vertexCount, "triangle strip " + std::to_string(item) + " (entry " + std::to_string(k) + ")",
                 path);
      continue;
    }
    for (std::size_t i = start; i + 2 < k; ++i) {
      const uint32_t a = static_cast<uint32_t>(list[i]), b = static_cast<uint32_t>(list[i + 1]),
                     c = static_cast<uint32_t>(list[i + 2]);
      if (options.skipJoiningTriangles && (a == b || b == c || a == c)) continue;
      if ((i - start) % 2 == 0) addFace(soup, {a, b, c});
      else addFace(soup, {b, a, c});
    }
    start = k + 1;
  }
}

}  // namespace

bool plyHasTriangleStrips(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  Header header;
  if (!in || !readHeader(in, header, nullptr)) return false;
  for (const Element& element : header.elements)
    if (element.name == "tristrips") return true;
  return false;
}

PolygonSoup readPlyWithStrips(const std::filesystem::path& path, std::vector<float>* greys,
                              const PlyStripOptions& options) {
  std::ifstream in(path, std::ios::binary);
  Header header;
  if (!in || !readHeader(in, header, &path)) damaged(path, "the PLY header is missing or incomplete");
  ValueReader values(in, header.encoding, path);
  PolygonSoup soup;
  std::size_t vertexCount = 0;
  bool verticesRead = false;
  std::vector<long long> list;
  for (const Element& element : header.elements) {
    const Columns columns = columnsOf(element, verticesRead, path);
    if (columns.isVertex) {
      vertexCount = element.count;
      verticesRead = true;
      soup.positions.resize(vertexCount);
      if (greys) greys->assign(vertexCount, std::numeric_limits<float>::quiet_NaN());
    }
    for (std::size_t item = 0; item < element.count; ++item) {
      readItem(values, element, columns, path, list, columns.isVertex ? &soup.positions[item] : nullptr,
               columns.isVertex && greys ? &(*greys)[item] : nullptr);
      if (columns.isFace) {
        for (long long index : list) checkIndex(index, vertexCount, "face " + std::to_string(item), path);
        for (long long index : list) soup.indices.push_back(static_cast<uint32_t>(index));
        soup.faceStart.push_back(static_cast<uint32_t>(soup.indices.size()));
      } else if (columns.isStrips) {
        appendStrips(list, item, vertexCount, options, path, soup);
      }
    }
  }
  if (!verticesRead) damaged(path, "the PLY file has no vertex element");
  return soup;
}

}  // namespace cubist
