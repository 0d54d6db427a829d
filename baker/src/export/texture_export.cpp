// --export-textures: the asset's texture arrays as multi-subimage, mip-mapped EXR files.
#include <OpenImageIO/imageio.h>

#include <memory>
#include <system_error>

#include "cubist/baker/export/texture_export.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

void writeArray(const std::filesystem::path& path, const AssetTextureArray& array, const char* name) {
  namespace oiio = OIIO;
  std::unique_ptr<oiio::ImageOutput> out = oiio::ImageOutput::create(path.string());
  if (!out) throw InputError(path.string() + ": OpenImageIO cannot write EXR (" + oiio::geterror() + ")");
  if (!out->supports("multiimage") || !out->supports("mipmap"))
    throw InputError(path.string() + ": this OpenImageIO's EXR writer lacks subimages or mipmaps");
  std::vector<oiio::ImageSpec> specs;
  for (uint32_t l = 0; l < array.layers; ++l) {
    oiio::ImageSpec spec(int(array.layerSize), int(array.layerSize), int(array.channels), oiio::TypeDesc::HALF);
    spec.channelnames.clear();
    const char* names[] = {"R", "G", "B"};
    for (uint32_t c = 0; c < array.channels; ++c) spec.channelnames.emplace_back(array.channels == 1 ? "Y" : names[c]);
    spec.attribute("oiio:subimagename", std::string(name) + "-layer-" + std::to_string(l));
    spec.attribute("textureformat", "Plain Texture");  // OpenEXR: tiled, MIPMAP_LEVELS
    spec.attribute("openexr:levelmode", 1);
    spec.tile_width = spec.tile_height = std::min(64, int(array.layerSize));
    specs.push_back(spec);
  }
  if (!out->open(path.string(), int(specs.size()), specs.data()))
    throw InputError(path.string() + ": cannot write (" + out->geterror() + ")");
  for (uint32_t l = 0; l < array.layers; ++l) {
    if (l > 0 && !out->open(path.string(), specs[l], oiio::ImageOutput::AppendSubimage))
      throw InputError(path.string() + ": cannot append layer " + std::to_string(l) + " (" + out->geterror() + ")");
    for (uint32_t m = 0; m < array.levels.size(); ++m) {
      if (m > 0) {
        oiio::ImageSpec level = specs[l];
        level.width = level.full_width = int(array.levelSize(m));
        level.height = level.full_height = int(array.levelSize(m));
        if (!out->open(path.string(), level, oiio::ImageOutput::AppendMIPLevel))
          throw InputError(path.string() + ": cannot append mip level " + std::to_string(m) + " (" + out->geterror() + ")");
      }
      const uint16_t* data = array.levels[m].data() + array.texelIndex(m, l, 0, 0);
      if (!out->write_image(oiio::TypeDesc::HALF, data))
        throw InputError(path.string() + ": cannot write layer " + std::to_string(l) + " level " +
                         std::to_string(m) + " (" + out->geterror() + ")");
    }
  }
  if (!out->close()) throw InputError(path.string() + ": cannot finish (" + out->geterror() + ")");
}

}  // namespace

void writeTextureArrays(const std::filesystem::path& directory, const AssetDisplacement& displacement) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error)
    throw InputError(directory.string() + ": cannot create the folder (" + error.message() +
                     "); choose another --export-textures");
  writeArray(directory / "displacement.exr", displacement.displacement, "displacement");
  writeArray(directory / "normals.exr", displacement.normals, "normals");
}

}  // namespace cubist
