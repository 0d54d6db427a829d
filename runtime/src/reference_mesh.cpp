#include "reference_mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

#include "cubist/engine/error.h"

namespace cubist::runtime {
namespace {

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what);
}

constexpr const char* kPlyLayout =
    "cubist-view reads only the binary PLY that cubist-mesh-reference --write-levels writes "
    "(binary_little_endian 1.0, vertex float x y z, face list uchar uint vertex_indices)";

// The header's lines in order (comments dropped), and where the data starts.
struct PlyHeader {
  std::vector<std::string> lines;
  std::size_t dataOffset = 0;
};

// From `at`, the start of the line after "ply".
PlyHeader splitHeader(const std::filesystem::path& path, const std::string& bytes, std::size_t at) {
  PlyHeader header;
  // A header longer than this is not one cubist-mesh-reference wrote (its own is ~200 bytes).
  constexpr std::size_t kMaxHeader = 1 << 16;
  while (true) {
    const std::size_t end = bytes.find('\n', at);
    if (end == std::string::npos || end > kMaxHeader)
      refuse(path, "no end_header line; " + std::string(kPlyLayout));
    std::string line = bytes.substr(at, end - at);
    at = end + 1;
    if (line.rfind("comment", 0) == 0 && (line.size() == 7 || line[7] == ' ')) continue;
    if (line == "end_header") break;
    header.lines.push_back(std::move(line));
  }
  header.dataOffset = at;
  return header;
}

// "element NAME COUNT" with a plain decimal count.
uint64_t elementCount(const std::filesystem::path& path, const std::string& line, const std::string& name) {
  const std::string prefix = "element " + name + " ";
  if (line.rfind(prefix, 0) != 0)
    refuse(path, "expected 'element " + name + " COUNT', found '" + line + "'; " + kPlyLayout);
  const std::string digits = line.substr(prefix.size());
  if (digits.empty() || digits.size() > 10 || !std::all_of(digits.begin(), digits.end(), [](unsigned char c) {
        return c >= '0' && c <= '9';
      }))
    refuse(path, "'" + line + "' has no valid count");
  return std::stoull(digits);
}

uint32_t u32At(const std::string& bytes, std::size_t at) {
  uint32_t v = 0;
  for (int b = 0; b < 4; ++b) v |= uint32_t(static_cast<unsigned char>(bytes[at + std::size_t(b)])) << (8 * b);
  return v;
}

const nlohmann::json& field(const std::filesystem::path& json, const nlohmann::json& object, const char* name) {
  if (!object.is_object() || !object.contains(name)) refuse(json, std::string("has no field '") + name + "'");
  return object.at(name);
}

template <typename T>
T number(const std::filesystem::path& json, const nlohmann::json& object, const char* name) {
  const nlohmann::json& v = field(json, object, name);
  if (!v.is_number()) refuse(json, std::string("field '") + name + "' is not a number");
  const T value = v.get<T>();
  if constexpr (std::is_floating_point_v<T>)
    if (!std::isfinite(value) || value < 0) refuse(json, std::string("field '") + name + "' is not a distance");
  return value;
}

std::string text(const std::filesystem::path& json, const nlohmann::json& object, const char* name) {
  const nlohmann::json& v = field(json, object, name);
  if (!v.is_string()) refuse(json, std::string("field '") + name + "' is not a string");
  return v.get<std::string>();
}

}  // namespace

IndexedMesh readBinaryPly(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, "cannot be opened");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  if (bytes.rfind("ply\n", 0) != 0) refuse(path, std::string("is not a PLY file (no 'ply' line); ") + kPlyLayout);

  const PlyHeader header = splitHeader(path, bytes, 4);
  const std::vector<std::string>& h = header.lines;
  if (h.size() != 7) refuse(path, "has " + std::to_string(h.size()) + " header lines, not 7; " + kPlyLayout);
  if (h[0] != "format binary_little_endian 1.0")
    refuse(path, "'" + h[0] + "' is not 'format binary_little_endian 1.0'; " + kPlyLayout);
  const uint64_t vertices = elementCount(path, h[1], "vertex");
  const char* axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (h[2 + std::size_t(k)] != std::string("property float ") + axes[k])
      refuse(path, "expected 'property float " + std::string(axes[k]) + "', found '" + h[2 + std::size_t(k)] + "'; " +
                       kPlyLayout);
  const uint64_t faces = elementCount(path, h[5], "face");
  if (h[6] != "property list uchar uint vertex_indices")
    refuse(path, "expected 'property list uchar uint vertex_indices', found '" + h[6] + "'; " + kPlyLayout);
  if (vertices < 3 || faces < 1)
    refuse(path, "has " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
                     " faces; a mesh needs at least 3 and 1");

  const std::size_t data = header.dataOffset;
  const uint64_t expected = data + 12 * vertices + 13 * faces;
  if (bytes.size() != expected)
    refuse(path, std::string(bytes.size() < expected ? "is truncated" : "has trailing bytes") + ": " +
                     std::to_string(bytes.size()) + " bytes where the header's " + std::to_string(vertices) +
                     " vertices and " + std::to_string(faces) + " triangles make " + std::to_string(expected));

  IndexedMesh mesh;
  mesh.positions.resize(vertices);
  for (std::size_t v = 0; v < vertices; ++v) {
    glm::vec3& p = mesh.positions[v];
    for (int k = 0; k < 3; ++k) p[k] = std::bit_cast<float>(u32At(bytes, data + 12 * v + 4 * std::size_t(k)));
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      refuse(path, "vertex " + std::to_string(v) + " has a non-finite position");
  }
  mesh.indices.resize(3 * faces);
  const std::size_t faceData = data + 12 * vertices;
  for (std::size_t f = 0; f < faces; ++f) {
    const std::size_t at = faceData + 13 * f;
    const unsigned count = static_cast<unsigned char>(bytes[at]);
    if (count != 3)
      refuse(path, "face " + std::to_string(f) + " has " + std::to_string(count) + " corners; only triangles are read");
    for (std::size_t k = 0; k < 3; ++k) {
      const uint32_t index = u32At(bytes, at + 1 + 4 * k);
      if (index >= vertices)
        refuse(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(index) + " of " +
                         std::to_string(vertices));
      mesh.indices[3 * f + k] = index;
    }
  }
  return mesh;
}

std::vector<glm::vec3> vertexNormals(const IndexedMesh& mesh) {
  std::vector<glm::vec3> sums(mesh.positions.size(), glm::vec3(0.0f));
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
    // Twice the triangle's area along its normal.
    const glm::vec3 n = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    sums[a] += n;
    sums[b] += n;
    sums[c] += n;
  }
  for (glm::vec3& n : sums) {
    const float length = glm::length(n);
    n = length > 0.0f && std::isfinite(length) ? n / length : glm::vec3(0.0f, 1.0f, 0.0f);
  }
  return sums;
}

ReferenceLevels readReferenceLevels(const std::filesystem::path& dir) {
  ReferenceLevels out;
  out.json = dir / "levels.json";
  std::ifstream in(out.json);
  if (!in)
    refuse(out.json, "cannot be opened; write the reference with cubist-mesh-reference --mesh M --write-levels " +
                         dir.string());
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    refuse(out.json, std::string("is not JSON (") + e.what() + ")");
  }
  if (text(out.json, doc, "format") != "cubist-mesh-levels")
    refuse(out.json, "is not a cubist-mesh-levels file (format '" + text(out.json, doc, "format") + "')");
  if (number<int>(out.json, doc, "version") != 1)
    refuse(out.json, "has version " + std::to_string(number<int>(out.json, doc, "version")) + "; this reader takes 1");
  out.meshContentHash = text(out.json, doc, "mesh_content_hash");
  out.diagonal = number<double>(out.json, doc, "diagonal");
  const nlohmann::json& input = field(out.json, doc, "input");
  out.input = dir / text(out.json, input, "file");
  out.inputTriangles = number<uint64_t>(out.json, input, "triangles");
  const nlohmann::json& levels = field(out.json, doc, "levels");
  if (!levels.is_array() || levels.empty()) refuse(out.json, "field 'levels' is not a non-empty list");
  for (const nlohmann::json& level : levels)
    out.levels.push_back({dir / text(out.json, level, "file"), number<double>(out.json, level, "ratio"),
                          number<uint64_t>(out.json, level, "triangles"), number<double>(out.json, level, "hausdorff"),
                          number<double>(out.json, level, "hausdorff_relative")});
  return out;
}

double pixelsPerUnit(const glm::mat4& viewProjection, const glm::vec3& point, uint32_t heightPixels) {
  const glm::vec4 clip = viewProjection * glm::vec4(point, 1.0f);
  CUBIST_ASSERT(clip.w > 0.0f, "the point must be in front of the camera");
  // ndc_y = clip.y / clip.w; its gradient over the world position (rows of the matrix).
  const glm::vec3 rowY(viewProjection[0][1], viewProjection[1][1], viewProjection[2][1]);
  const glm::vec3 rowW(viewProjection[0][3], viewProjection[1][3], viewProjection[2][3]);
  const glm::vec3 gradient = (rowY * clip.w - rowW * clip.y) / (clip.w * clip.w);
  return 0.5 * double(heightPixels) * double(glm::length(gradient));
}

std::size_t chooseLevel(const std::vector<ReferenceLevel>& levels, double pixelsPerUnit, double tauPixels) {
  CUBIST_ASSERT(!levels.empty(), "a LOD chain needs a level");
  std::optional<std::size_t> best;
  std::size_t finest = 0;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    if (levels[k].hausdorff < levels[finest].hausdorff) finest = k;
    if (levels[k].hausdorff * pixelsPerUnit <= tauPixels && (!best || levels[k].triangles < levels[*best].triangles))
      best = k;
  }
  return best.value_or(finest);
}

}  // namespace cubist::runtime

namespace cubist::runtime {
namespace {

// A file's faces before they are checked and fanned into triangles.
struct FaceSoup {
  IndexedMesh mesh;
  std::vector<std::vector<long>> faces;
  std::vector<std::size_t> faceLine;  // OBJ: the line of each face (OFF: 0, not tracked)
};

[[noreturn]] void meshFileError(const std::filesystem::path& path, std::size_t line, const std::string& what) {
  throw InputError(path.string() + (line ? ":" + std::to_string(line) : std::string()) + ": " + what +
                   "; re-export the mesh");
}

FaceSoup readOffFaces(std::istream& in, const std::filesystem::path& path) {
  FaceSoup soup;
  std::vector<std::string> tokens;
  for (std::string line; std::getline(in, line);) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    for (std::string w; words >> w;) tokens.push_back(w);
  }
  std::size_t at = 0;
  const auto next = [&]() -> const std::string& {
    if (at >= tokens.size()) meshFileError(path, 0, "the file ends early");
    return tokens[at++];
  };
  if (next() != "OFF") meshFileError(path, 0, "not an OFF file");
  try {
    const std::size_t vertices = std::stoul(next());
    const std::size_t faceCount = std::stoul(next());
    (void)std::stoul(next());  // the edge count, unused
    for (std::size_t v = 0; v < vertices; ++v) {
      glm::vec3 p;
      for (int c = 0; c < 3; ++c) p[c] = std::stof(next());
      soup.mesh.positions.push_back(p);
    }
    for (std::size_t f = 0; f < faceCount; ++f) {
      const std::size_t n = std::stoul(next());
      std::vector<long> face;
      for (std::size_t k = 0; k < n; ++k) face.push_back(std::stol(next()));
      soup.faces.push_back(face);
      soup.faceLine.push_back(0);
    }
  } catch (const std::logic_error&) {
    meshFileError(path, 0, "a count, coordinate or index is not a number");
  }
  return soup;
}

FaceSoup readObjFaces(std::istream& in, const std::filesystem::path& path) {
  FaceSoup soup;
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::istringstream words(line);
    std::string kind;
    words >> kind;
    if (kind == "v") {
      glm::vec3 p;
      if (!(words >> p.x >> p.y >> p.z)) meshFileError(path, number, "a vertex needs three coordinates");
      soup.mesh.positions.push_back(p);
    } else if (kind == "f") {
      std::vector<long> face;
      for (std::string w; words >> w;) {
        try {
          const long i = std::stol(w.substr(0, w.find('/')));
          face.push_back(i < 0 ? long(soup.mesh.positions.size()) + i : i - 1);
        } catch (const std::logic_error&) {
          meshFileError(path, number, "a face index is not a number");
        }
      }
      soup.faces.push_back(face);
      soup.faceLine.push_back(number);
    }
  }
  return soup;
}

}  // namespace

IndexedMesh readTriangleMesh(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".ply") return readBinaryPly(path);
  if (ext != ".off" && ext != ".obj")
    throw InputError(path.string() + ": pictures of the input are drawn from OFF, OBJ or cubist-mesh-reference's PLY, "
                                     "not '" + path.extension().string() + "'; convert the mesh or leave it out");
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open the mesh");
  FaceSoup soup = ext == ".off" ? readOffFaces(in, path) : readObjFaces(in, path);
  IndexedMesh& mesh = soup.mesh;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const std::vector<long>& face = soup.faces[f];
    if (face.size() < 3) meshFileError(path, soup.faceLine[f], "a face has fewer than three corners");
    for (const long i : face)
      if (i < 0 || std::size_t(i) >= mesh.positions.size())
        meshFileError(path, soup.faceLine[f], "a face refers to a missing vertex");
    for (std::size_t k = 1; k + 1 < face.size(); ++k)
      mesh.indices.insert(mesh.indices.end(), {uint32_t(face[0]), uint32_t(face[k]), uint32_t(face[k + 1])});
  }
  if (mesh.indices.empty()) meshFileError(path, 0, "the mesh has no faces");
  for (const glm::vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) meshFileError(path, 0, "a vertex is not finite");
  return std::move(soup.mesh);
}

}  // namespace cubist::runtime
