// The only test file that includes OpenImageIO.
#include "image_compare.h"

#include <sstream>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace cubist::test {
namespace {

std::string writeFailureImages(const OIIO::ImageBuf& actual, const OIIO::ImageBuf* golden,
                               const std::filesystem::path& outputDir, const std::string& name) {
  std::filesystem::create_directories(outputDir);
  const std::filesystem::path actualPath = outputDir / (name + ".actual.png");
  actual.write(actualPath.string());
  std::string paths = " actual: " + actualPath.string();
  if (golden) {
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(actual, *golden);
    diff = OIIO::ImageBufAlgo::mul(diff, 8.0f);
    // Opaque, so the amplified difference is visible in any viewer.
    OIIO::ImageBufAlgo::fill(diff, {1.0f}, OIIO::ROI(0, diff.spec().width, 0, diff.spec().height, 0, 1, 3, 4));
    const std::filesystem::path diffPath = outputDir / (name + ".diff.png");
    diff.write(diffPath.string(), OIIO::TypeDesc::UINT8);
    paths += " diff (x8): " + diffPath.string();
  }
  return paths;
}

}  // namespace

ImageComparison compareToGolden(const std::filesystem::path& actualPath, const std::filesystem::path& goldenPath,
                                const ImageTolerance& tolerance, const std::filesystem::path& outputDir,
                                const std::string& name) {
  ImageComparison result;
  OIIO::ImageBuf actual(actualPath.string());
  if (!actual.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    result.summary = "cannot read " + actualPath.string() + ": " + actual.geterror();
    return result;
  }
  if (!std::filesystem::exists(goldenPath)) {
    result.summary = "no golden image " + goldenPath.string() + " (create it with tools/update-goldens);" +
                     writeFailureImages(actual, nullptr, outputDir, name);
    return result;
  }
  OIIO::ImageBuf golden(goldenPath.string());
  if (!golden.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    result.summary = "cannot read " + goldenPath.string() + ": " + golden.geterror();
    return result;
  }
  const OIIO::ImageSpec& a = actual.spec();
  const OIIO::ImageSpec& g = golden.spec();
  if (a.width != g.width || a.height != g.height || a.nchannels != g.nchannels) {
    std::ostringstream s;
    s << "size differs: actual " << a.width << "x" << a.height << "x" << a.nchannels << ", golden " << g.width
      << "x" << g.height << "x" << g.nchannels << ";" << writeFailureImages(actual, nullptr, outputDir, name);
    result.summary = s.str();
    return result;
  }

  OIIO::ImageBufAlgo::CompareResults c =
      OIIO::ImageBufAlgo::compare(actual, golden, tolerance.pixelThreshold, tolerance.pixelThreshold);
  const double pixels = static_cast<double>(a.width) * a.height;
  const double failingFraction = static_cast<double>(c.nfail) / pixels;
  // OIIO sets c.error as soon as one pixel passes the fail threshold, which would make the
  // failing-pixel fraction below dead; the sizes were checked above, so the tolerance decides.
  result.passed = failingFraction <= tolerance.maxFailingFraction && c.meanerror <= tolerance.maxMeanError;
  std::ostringstream s;
  s << name << ": " << c.nfail << " of " << static_cast<long>(pixels) << " pixels differ by more than "
    << tolerance.pixelThreshold * 255.0f << "/255 (" << failingFraction * 100.0 << "%, allowed "
    << tolerance.maxFailingFraction * 100.0 << "%); mean error " << c.meanerror * 255.0 << "/255 (allowed "
    << tolerance.maxMeanError * 255.0 << "/255); max " << c.maxerror * 255.0 << "/255 at (" << c.maxx << ","
    << c.maxy << ")";
  if (!result.passed) s << ";" << writeFailureImages(actual, &golden, outputDir, name);
  result.summary = s.str();
  return result;
}

}  // namespace cubist::test
