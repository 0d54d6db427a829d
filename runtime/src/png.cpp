// PNG output through OpenImageIO, kept in its own translation unit (OIIO is heavy).
#include <system_error>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "cubist/engine/error.h"
#include "cubist/runtime/view.h"

namespace cubist::runtime {
namespace {

void writeWith(const std::filesystem::path& path, const RgbaImage& image) {
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw InputError("cannot write " + path.string() + ": " + OIIO::geterror());
  OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height), 4, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) ||
      !out->close())
    throw InputError("cannot write " + path.string() + ": " + out->geterror());
}

}  // namespace

void writePng(const std::filesystem::path& path, const RgbaImage& image) {
  CUBIST_ASSERT(image.pixels.size() == std::size_t{image.width} * image.height * 4, "RGBA8 pixel count");
  // Written beside the target, then renamed over it: the image appears whole or not at all.
  // The temporary keeps the extension, which is how OpenImageIO picks the format.
  std::filesystem::path temporary = path;
  std::string name = path.stem().string();
  name.insert(0, 1, '.');
  name += ".tmp" + std::to_string(getpid());
  name += path.extension().string();
  temporary.replace_filename(name);
  try {
    writeWith(temporary, image);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw InputError("cannot write " + path.string() + ": " + error.message());
  }
}

}  // namespace cubist::runtime
