#pragma once
// The paint out of Cubist (docs/painting.md): an atlas image of every face's paint texels and a
// mesh whose UVs address it, so a texture painter (Blender, ArmorPaint) can go on from it.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/vec2.hpp>

#include "cubist/engine/asset.h"
#include "cubist/paint/paint_surface.h"

namespace cubist::paint {

// Every face's (R + 1)^2 texels as one block of pixels, blocks in rows of `columns`, each with a
// one-pixel gutter that repeats its border (so bilinear filtering at a block's rim reads only
// the face's own texels). Pixel rows run top to bottom; texel (i, j) of face f is pixel
// (x_f + 1 + i, y_f + 1 + j).
struct PaintAtlas {
  uint32_t resolution = 0;  // R
  uint32_t columns = 0, rows = 0;
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, sRGB colour, straight alpha

  uint32_t block() const { return resolution + 3; }
  // The image coordinates in [0, 1]^2 (origin top left, as glTF's) of (u, v) on `face`: the
  // centre of the pixel of texel (u R, v R), so that texel-corner samples land on pixel centres.
  glm::vec2 uv(uint32_t face, float u, float v) const;
};

PaintAtlas makePaintAtlas(const AssetPaint& paint, uint32_t faces);

// PNG: 8-bit RGBA as stored (straight alpha, sRGB). EXR: half-float RGBA as EXR's convention
// has it, linear colour premultiplied by alpha. Throws InputError for another extension or a file it cannot write.
void writePaintAtlas(const std::filesystem::path& path, const PaintAtlas& atlas);

enum class ExportMesh {
  Dense,  // each base face tessellated `segments` x `segments` on the chosen surface
  Base,   // S_0's quads with their corners' atlas UVs
};

struct PaintMeshOptions {
  ExportMesh mesh = ExportMesh::Dense;
  // Segments a face side of the dense surface: the paint's texels are bilinear inside a face,
  // and 8 keeps a content model's mesh under a few hundred thousand triangles.
  uint32_t segments = 8;
  SurfaceChoice surface;  // the dense surface's (M by default)
};

// An OBJ (with a .mtl beside it naming the image) or a glTF 2.0 (buffers inline, the image by
// its file name) whose base-colour texture is `image`, written beside it. Throws InputError for
// another extension.
void writePaintedMesh(const std::filesystem::path& path, const Asset& asset, const PaintAtlas& atlas,
                      const std::filesystem::path& image, const PaintMeshOptions& options = {});

}  // namespace cubist::paint
