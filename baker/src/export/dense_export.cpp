// Dense surface reconstruction, welding, OBJ / glTF export (dense_export.h).
#include "cubist/baker/export/dense_export.h"
#include "cubist/baker/common/edge_key.h"
#include "cubist/baker/common/obj_writer.h"
#include "cubist/engine/data_uri.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {
namespace {

struct PositionKey {
  uint32_t x, y, z;
  bool operator==(const PositionKey&) const = default;
};
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    return std::size_t(k.x) * 0x9E3779B97F4A7C15ull ^ std::size_t(k.y) * 0xC2B2AE3D27D4EB4Full ^
           std::size_t(k.z) * 0x165667B19E3779F9ull;
  }
};
PositionKey keyOf(const glm::vec3& p) {
  // +0 and -0 are the same position.
  const auto bits = [](float v) { return std::bit_cast<uint32_t>(v == 0.0f ? 0.0f : v); };
  return {bits(p.x), bits(p.y), bits(p.z)};
}

void writeGltf(const std::filesystem::path& path, const QuadMesh& mesh) {
  const TriangleMesh triangles = triangulate(mesh);
  std::vector<uint8_t> buffer;
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::dvec3& p : triangles.positions) {
    const glm::vec3 q(p);
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
    for (int c = 0; c < 3; ++c) {
      const uint32_t bits = std::bit_cast<uint32_t>(q[c]);
      for (int b = 0; b < 4; ++b) buffer.push_back(uint8_t(bits >> (8 * b)));
    }
  }
  const std::size_t positionBytes = buffer.size();
  for (const auto& t : triangles.triangles)
    for (uint32_t v : t)
      for (int b = 0; b < 4; ++b) buffer.push_back(uint8_t(v >> (8 * b)));
  using nlohmann::json;
  const json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "cubist-bake"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({{{"mesh", 0}, {"name", "dense"}}})},
      {"meshes", json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}})}}})},
      {"buffers", json::array({{{"byteLength", buffer.size()},
                                {"uri", base64DataUri("application/octet-stream", buffer)}}})},
      {"bufferViews", json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", positionBytes}, {"target", 34962}},
                                   {{"buffer", 0}, {"byteOffset", positionBytes},
                                    {"byteLength", buffer.size() - positionBytes}, {"target", 34963}}})},
      {"accessors", json::array({{{"bufferView", 0}, {"componentType", 5126}, {"count", triangles.positions.size()},
                                  {"type", "VEC3"}, {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}},
                                 {{"bufferView", 1}, {"componentType", 5125},
                                  {"count", 3 * triangles.triangles.size()}, {"type", "SCALAR"}}})}};
  writeFileAtomically(path, gltf.dump() + "\n");
}

}  // namespace

DenseSurface reconstructDenseSurface(const Asset& asset, const AccPatches& patches, uint32_t resolution) {
  CUBIST_ASSERT(asset.displacement.has_value(), "the asset has displacement");
  const std::size_t faces = asset.base.quads.size();
  uint32_t r = resolution;
  if (r == 0)
    for (uint32_t f = 0; f < faces; ++f) r = std::max(r, asset.displacement->tile(f).size);
  const std::size_t perFace = std::size_t(r + 1) * (r + 1);
  std::vector<glm::vec3> points(faces * perFace);
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < faces; ++f)
    for (uint32_t j = 0; j <= r; ++j)
      for (uint32_t i = 0; i <= r; ++i)
        points[f * perFace + j * (r + 1) + i] =
            displacedPosition(asset, patches, uint32_t(f), float(i) / float(r), float(j) / float(r), float(r));
  DenseSurface dense;
  std::unordered_map<PositionKey, uint32_t, PositionHash> welded;
  welded.reserve(points.size());
  std::vector<uint32_t> id(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto [it, inserted] = welded.try_emplace(keyOf(points[k]), uint32_t(dense.mesh.positions.size()));
    if (inserted) dense.mesh.positions.emplace_back(points[k]);
    id[k] = it->second;
  }
  dense.mesh.quads.reserve(faces * r * r);
  for (std::size_t f = 0; f < faces; ++f)
    for (uint32_t j = 0; j < r; ++j)
      for (uint32_t i = 0; i < r; ++i) {
        const auto at = [&](uint32_t a, uint32_t b) { return id[f * perFace + (j + b) * (r + 1) + i + a]; };
        dense.mesh.quads.push_back({at(0, 0), at(1, 0), at(1, 1), at(0, 1)});
      }
  dense.resolution = r;
  dense.texelVertex = id;
  // An edge used by one quad only is open: every edge as (smaller, larger) vertex, sorted, and
  // the runs of one counted (a tree over millions of edge uses is far slower).
  std::vector<uint64_t> edges;
  edges.reserve(4 * dense.mesh.quads.size());
  for (const auto& q : dense.mesh.quads)
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = q[std::size_t(k)], b = q[std::size_t((k + 1) % 4)];
      edges.push_back(detail::undirectedEdgeKey(a, b));
    }
  std::sort(edges.begin(), edges.end());
  for (std::size_t run = 0; run < edges.size();) {
    std::size_t end = run + 1;
    while (end < edges.size() && edges[end] == edges[run]) ++end;
    if (end - run == 1) ++dense.openEdges;
    run = end;
  }
  return dense;
}

void writeDenseSurface(const std::filesystem::path& path, const QuadMesh& mesh) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".obj") {
    writeObj(path, mesh);
  } else if (ext == ".gltf") {
    writeGltf(path, mesh);
  } else {
    throw InputError(path.string() + ": --export-dense writes .obj or .gltf, not '" +
                     path.extension().string() + "'; name the file FILE.obj or FILE.gltf");
  }
}

}  // namespace cubist
