// --export-textures: the bake's full-precision level-0 tiles as one EXR image (texture_export.h).
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <memory>
#include <system_error>

#include "cubist/baker/export/texture_export.h"
#include "cubist/engine/error.h"

namespace cubist {

void writeTextureArrays(const std::filesystem::path& directory, const FaceTiles& tiles) {
  namespace oiio = OIIO;
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error)
    throw InputError(directory.string() + ": cannot create the folder (" + error.message() +
                     "); choose another --export-textures");
  const std::filesystem::path path = directory / "displacement.exr";
  const uint32_t side = tiles.size + 1;
  const std::size_t faces = tiles.data.size() / (std::size_t(side) * side * tiles.channels);
  const uint32_t columns = std::max<uint32_t>(1, uint32_t(std::ceil(std::sqrt(double(faces)))));
  const uint32_t rows = uint32_t((faces + columns - 1) / columns);
  std::unique_ptr<oiio::ImageOutput> out = oiio::ImageOutput::create(path.string());
  if (!out) throw InputError(path.string() + ": OpenImageIO cannot write EXR (" + oiio::geterror() + ")");
  oiio::ImageSpec spec(int(columns * side), int(rows * side), int(tiles.channels), oiio::TypeDesc::FLOAT);
  spec.channelnames.clear();
  const char* names[] = {"R", "G", "B"};
  for (uint32_t c = 0; c < tiles.channels; ++c) spec.channelnames.emplace_back(tiles.channels == 1 ? "Y" : names[c]);
  spec.attribute("cubist:tile_size", int(tiles.size));
  spec.attribute("cubist:faces", int(faces));
  spec.attribute("cubist:layout", "face f's (size+1)^2 texels at column f % columns, row f / columns");
  std::vector<float> pixels(std::size_t(spec.width) * spec.height * tiles.channels, 0.0f);
  for (std::size_t f = 0; f < faces; ++f)
    for (uint32_t j = 0; j < side; ++j)
      for (uint32_t i = 0; i < side; ++i) {
        const std::size_t x = (f % columns) * side + i, y = (f / columns) * side + j;
        std::copy_n(tiles.at(f, i, j), tiles.channels, &pixels[(y * spec.width + x) * tiles.channels]);
      }
  if (!out->open(path.string(), spec) || !out->write_image(oiio::TypeDesc::FLOAT, pixels.data()) || !out->close())
    throw InputError(path.string() + ": cannot write (" + out->geterror() + ")");
}

}  // namespace cubist
