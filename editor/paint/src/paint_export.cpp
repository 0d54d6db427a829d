// The atlas image and the UV'd mesh (paint_export.h).
#include "cubist/paint/paint_export.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cubist/engine/atomic_file.h"
#include "cubist/engine/data_uri.h"
#include "cubist/engine/error.h"
#include "cubist/engine/paint_sampling.h"

namespace cubist::paint {
namespace {

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

// The mesh as plain arrays: per vertex a position and an atlas UV, three indices a triangle.
struct UvMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec2> uvs;
  std::vector<uint32_t> triangles;
};

UvMesh buildUvMesh(const Asset& asset, const PaintAtlas& atlas, const PaintMeshOptions& options) {
  UvMesh mesh;
  const uint32_t faces = uint32_t(asset.base.quads.size());
  if (options.mesh == ExportMesh::Base) {
    // Corners unshared: a vertex's UV differs per face.
    const float corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (uint32_t f = 0; f < faces; ++f) {
      const uint32_t first = uint32_t(mesh.positions.size());
      for (int k = 0; k < 4; ++k) {
        mesh.positions.push_back(asset.base.positions[asset.base.quads[f][std::size_t(k)]]);
        mesh.uvs.push_back(atlas.uv(f, corner[k][0], corner[k][1]));
      }
      for (const uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.triangles.push_back(first + k);
    }
    return mesh;
  }
  const uint32_t n = options.segments;
  if (n < 1 || n > 256) throw InputError("the dense mesh's segments are " + std::to_string(n) + "; give 1..256");
  const PaintSurface surface(asset, options.surface, 1);
  for (uint32_t f = 0; f < faces; ++f) {
    const uint32_t first = uint32_t(mesh.positions.size());
    for (uint32_t b = 0; b <= n; ++b)
      for (uint32_t a = 0; a <= n; ++a) {
        const float u = float(a) / float(n), v = float(b) / float(n);
        mesh.positions.push_back(surface.position(f, u, v));
        mesh.uvs.push_back(atlas.uv(f, u, v));
      }
    for (uint32_t b = 0; b < n; ++b)
      for (uint32_t a = 0; a < n; ++a) {
        const uint32_t v00 = first + b * (n + 1) + a, v10 = v00 + 1, v01 = v00 + n + 1, v11 = v01 + 1;
        for (const uint32_t v : {v00, v10, v11, v00, v11, v01}) mesh.triangles.push_back(v);
      }
  }
  return mesh;
}

void writeObj(const std::filesystem::path& path, const UvMesh& mesh, const std::filesystem::path& image) {
  const std::filesystem::path mtl = std::filesystem::path(path).replace_extension(".mtl");
  std::ostringstream obj;
  obj << "# cubist-paint: the paint atlas " << image.filename().string() << " on this mesh's UVs\n";
  obj << "mtllib " << mtl.filename().string() << "\nusemtl paint\n";
  obj.precision(9);
  for (const glm::vec3& p : mesh.positions) obj << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const glm::vec2& t : mesh.uvs) obj << "vt " << t.x << ' ' << 1.0f - t.y << '\n';  // OBJ's origin is bottom left
  for (std::size_t k = 0; k < mesh.triangles.size(); k += 3) {
    obj << 'f';
    for (std::size_t c = 0; c < 3; ++c) obj << ' ' << mesh.triangles[k + c] + 1 << '/' << mesh.triangles[k + c] + 1;
    obj << '\n';
  }
  writeFileAtomically(mtl, "newmtl paint\nKd 1 1 1\nmap_Kd " + image.filename().string() + "\n");
  writeFileAtomically(path, obj.str());
}

template <typename T>
void appendBytes(std::vector<uint8_t>& out, const T* data, std::size_t count) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T) * count);
  std::memcpy(out.data() + at, data, sizeof(T) * count);
}

void writeGltf(const std::filesystem::path& path, const UvMesh& mesh, const std::filesystem::path& image) {
  using nlohmann::json;
  std::vector<uint8_t> buffer;
  appendBytes(buffer, mesh.positions.data(), mesh.positions.size());
  const std::size_t uvAt = buffer.size();
  appendBytes(buffer, mesh.uvs.data(), mesh.uvs.size());
  const std::size_t indexAt = buffer.size();
  appendBytes(buffer, mesh.triangles.data(), mesh.triangles.size());
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "cubist-paint"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({{{"mesh", 0}, {"name", "painted"}}})},
      {"meshes", json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}},
                                                              {"indices", 2}, {"material", 0}, {"mode", 4}}})}}})},
      {"materials", json::array({{{"name", "paint"},
                                  {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}}}}})},
      {"textures", json::array({{{"source", 0}, {"sampler", 0}}})},
      {"samplers", json::array({{{"magFilter", 9729}, {"minFilter", 9729}, {"wrapS", 33071}, {"wrapT", 33071}}})},
      {"images", json::array({{{"uri", image.filename().string()}}})},
      {"buffers", json::array({{{"byteLength", buffer.size()}, {"uri", base64DataUri("application/octet-stream", buffer)}}})},
      {"bufferViews", json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", uvAt}, {"target", 34962}},
                                   {{"buffer", 0}, {"byteOffset", uvAt}, {"byteLength", indexAt - uvAt}, {"target", 34962}},
                                   {{"buffer", 0}, {"byteOffset", indexAt}, {"byteLength", buffer.size() - indexAt}, {"target", 34963}}})},
      {"accessors", json::array({{{"bufferView", 0}, {"componentType", 5126}, {"count", mesh.positions.size()},
                                  {"type", "VEC3"}, {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}},
                                 {{"bufferView", 1}, {"componentType", 5126}, {"count", mesh.uvs.size()}, {"type", "VEC2"}},
                                 {{"bufferView", 2}, {"componentType", 5125}, {"count", mesh.triangles.size()}, {"type", "SCALAR"}}})},
  };
  writeFileAtomically(path, gltf.dump() + "\n");
}

}  // namespace

glm::vec2 PaintAtlas::uv(uint32_t face, float u, float v) const {
  const float x = float((face % columns) * block()) + 1.0f + u * float(resolution) + 0.5f;
  const float y = float((face / columns) * block()) + 1.0f + v * float(resolution) + 0.5f;
  return {x / float(width), y / float(height)};
}

PaintAtlas makePaintAtlas(const AssetPaint& paint, uint32_t faces) {
  PaintAtlas atlas;
  atlas.resolution = paint.resolution;
  atlas.columns = std::max(1u, uint32_t(std::ceil(std::sqrt(double(faces)))));
  atlas.rows = std::max(1u, (faces + atlas.columns - 1) / atlas.columns);
  atlas.width = atlas.columns * atlas.block();
  atlas.height = atlas.rows * atlas.block();
  atlas.rgba.assign(std::size_t(atlas.width) * atlas.height * 4, 0);
  const int r = int(paint.resolution);
  for (uint32_t f = 0; f < faces; ++f) {
    const uint32_t x0 = (f % atlas.columns) * atlas.block(), y0 = (f / atlas.columns) * atlas.block();
    for (int y = -1; y <= r + 1; ++y)
      for (int x = -1; x <= r + 1; ++x) {
        const uint32_t word = paintWord(paint, f, uint32_t(std::clamp(x, 0, r)), uint32_t(std::clamp(y, 0, r)));
        uint8_t* px = &atlas.rgba[(std::size_t(y0 + uint32_t(y + 1)) * atlas.width + x0 + uint32_t(x + 1)) * 4];
        for (int c = 0; c < 4; ++c) px[c] = uint8_t((word >> (8 * c)) & 255u);
      }
  }
  return atlas;
}

void writePaintAtlas(const std::filesystem::path& path, const PaintAtlas& atlas) {
  const std::string ext = path.extension().string();
  if (ext != ".png" && ext != ".exr")
    throw InputError(path.string() + ": the atlas is written as .png or .exr, not '" + ext + "'");
  const std::filesystem::path temporary = std::filesystem::path(path).concat(".partial" + ext);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(temporary.string());
  if (!out) throw InputError(path.string() + ": cannot write the atlas (" + OIIO::geterror() + ")");
  const bool exr = ext == ".exr";
  OIIO::ImageSpec spec(int(atlas.width), int(atlas.height), 4, exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", exr ? "Linear" : "sRGB");
  if (!exr) spec.attribute("oiio:UnassociatedAlpha", 1);
  bool ok = out->open(temporary.string(), spec);
  if (ok && exr) {
    std::vector<float> pixels(atlas.rgba.size());
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      const float alpha = float(atlas.rgba[k - k % 4 + 3]) / 255.0f;
      pixels[k] = k % 4 == 3 ? alpha : srgbToLinear(float(atlas.rgba[k]) / 255.0f) * alpha;
    }
    ok = out->write_image(OIIO::TypeDesc::FLOAT, pixels.data());
  } else if (ok) {
    ok = out->write_image(OIIO::TypeDesc::UINT8, atlas.rgba.data());
  }
  ok = out->close() && ok;
  if (!ok) {
    std::filesystem::remove(temporary);
    throw InputError(path.string() + ": cannot write the atlas (" + out->geterror() + ")");
  }
  std::filesystem::rename(temporary, path);
}

void writePaintedMesh(const std::filesystem::path& path, const Asset& asset, const PaintAtlas& atlas,
                      const std::filesystem::path& image, const PaintMeshOptions& options) {
  const std::string ext = path.extension().string();
  if (ext != ".obj" && ext != ".gltf")
    throw InputError(path.string() + ": the painted mesh is written as .obj or .gltf, not '" + ext + "'");
  const UvMesh mesh = buildUvMesh(asset, atlas, options);
  if (ext == ".obj") writeObj(path, mesh, image);
  else writeGltf(path, mesh, image);
}

}  // namespace cubist::paint
