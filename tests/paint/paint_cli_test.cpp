// cubist-paint as a user runs it: a script painted into the sample asset, the atlas exported as
// PNG and EXR and round-tripped through OpenImageIO's oiiotool, the UV'd glTF and OBJ checked
// against the atlas, and bad inputs refused with one line and no output.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cubist/engine/asset.h"
#include "cubist/paint/paint_export.h"
#include "gltf_validator.h"
#include "run_process.h"

namespace cubist {
namespace {

namespace fs = std::filesystem;
const fs::path kSample = fs::path(CUBIST_BINARY_DIR) / "test-output/sample.cubist";
const fs::path kPolycube = fs::path(CUBIST_CONTENT_DIR) / "bunny-small.polycube.json";
const fs::path kScript = fs::path(CUBIST_SOURCE_DIR) / "tests/paint/sample-strokes.json";

fs::path outputDir(const std::string& name) {
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / ("paint-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

test::ProcessResult paint(const std::vector<std::string>& args) {
  std::vector<std::string> all = {CUBIST_PAINT_EXE};
  all.insert(all.end(), args.begin(), args.end());
  return test::runProcess(all);
}

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;
};
// Read as stored: a PNG's straight alpha is not premultiplied on the way in.
Image readImage(const fs::path& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path.string(), &config);
  EXPECT_TRUE(in) << path;
  if (!in) return {};
  Image image{in->spec().width, in->spec().height, in->spec().nchannels, {}};
  image.pixels.resize(std::size_t(image.width) * image.height * image.channels);
  EXPECT_TRUE(in->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::FLOAT, image.pixels.data()));
  return image;
}

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

std::vector<uint8_t> decodeBase64(const std::string& text) {
  std::vector<uint8_t> out;
  uint32_t bits = 0;
  int count = 0;
  for (const char c : text) {
    int v = c >= 'A' && c <= 'Z' ? c - 'A' : c >= 'a' && c <= 'z' ? c - 'a' + 26 : c >= '0' && c <= '9' ? c - '0' + 52
            : c == '+' ? 62 : c == '/' ? 63 : -1;
    if (v < 0) continue;
    bits = (bits << 6) | uint32_t(v);
    if ((count += 6) >= 8) out.push_back(uint8_t(bits >> (count -= 8)));
  }
  return out;
}

class PaintCli : public ::testing::Test {
protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kSample)) << kSample << " is missing: the CubistSampleAsset fixture makes it";
  }
};

TEST_F(PaintCli, PaintsAndExportsAnAtlasThatRoundTripsThroughOiiotool) {
  const fs::path dir = outputDir("export");
  const test::ProcessResult run = paint({kSample.string(), "--polycube", kPolycube.string(), "--script", kScript.string(),
                                         "-o", (dir / "painted.cubist").string(), "--atlas", (dir / "atlas.png").string(),
                                         "--mesh", (dir / "painted.gltf").string()});
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const Asset painted = readAsset(dir / "painted.cubist");  // the reader checks the shared texels
  ASSERT_TRUE(painted.paint && painted.polycube);
  const paint::PaintAtlas atlas = paint::makePaintAtlas(*painted.paint, uint32_t(painted.base.quads.size()));

  // The PNG holds the atlas exactly, and oiiotool copies it unchanged.
  const test::ProcessResult exr = paint({(dir / "painted.cubist").string(), "--atlas", (dir / "atlas.exr").string(),
                                         "--mesh", (dir / "painted.obj").string(), "--mesh-kind", "base"});
  ASSERT_EQ(exr.exitCode, 0) << exr.output;
  ASSERT_FALSE(std::string(CUBIST_OIIOTOOL).empty()) << "oiiotool (Debian: openimageio-tools) is needed";
  for (const char* name : {"atlas.png", "atlas.exr"}) {
    const fs::path copy = dir / (std::string("roundtrip-") + name);
    const test::ProcessResult tool = test::runProcess(
        {CUBIST_OIIOTOOL, "--iconfig", "oiio:UnassociatedAlpha", "1", (dir / name).string(), "-o", copy.string()});
    ASSERT_EQ(tool.exitCode, 0) << tool.output;
    const test::ProcessResult info = test::runProcess({CUBIST_OIIOTOOL, "--info", "-v", copy.string()});
    EXPECT_NE(info.output.find("R, G, B, A"), std::string::npos) << info.output;
  }
  const Image png = readImage(dir / "roundtrip-atlas.png"), half = readImage(dir / "roundtrip-atlas.exr");
  ASSERT_EQ(png.width, int(atlas.width));
  ASSERT_EQ(png.height, int(atlas.height));
  ASSERT_EQ(png.channels, 4);
  ASSERT_EQ(half.width, png.width);
  ASSERT_EQ(half.channels, 4);
  std::size_t painted8 = 0;
  for (std::size_t k = 0; k < atlas.rgba.size(); ++k) {
    const float stored = float(atlas.rgba[k]) / 255.0f;
    ASSERT_EQ(std::lround(png.pixels[k] * 255.0f), long(atlas.rgba[k])) << "PNG value " << k;
    const float alpha = float(atlas.rgba[k - k % 4 + 3]) / 255.0f;
    const float linear = k % 4 == 3 ? stored : srgbToLinear(stored) * alpha;  // EXR: premultiplied
    ASSERT_NEAR(half.pixels[k], linear, 1e-3f * linear + 1e-6f) << "EXR value " << k;
    painted8 += k % 4 == 3 && atlas.rgba[k] != 0;
  }
  EXPECT_GT(painted8, 1000u);

  // The glTF: inline buffer of the declared size, accessors inside it, UVs that land on the
  // painted texels' pixels, the image beside it.
  test::expectValidGltf(dir / "painted.gltf");
  std::ifstream in(dir / "painted.gltf");
  const nlohmann::json gltf = nlohmann::json::parse(in);
  const std::string uri = gltf["buffers"][0]["uri"];
  const std::vector<uint8_t> buffer = decodeBase64(uri.substr(uri.find(',') + 1));
  ASSERT_EQ(buffer.size(), gltf["buffers"][0]["byteLength"].get<std::size_t>());
  const std::size_t vertices = gltf["accessors"][0]["count"], uvs = gltf["accessors"][1]["count"];
  EXPECT_EQ(vertices, uvs);
  EXPECT_EQ(gltf["bufferViews"][0]["byteLength"].get<std::size_t>(), 12 * vertices);
  EXPECT_EQ(gltf["bufferViews"][1]["byteLength"].get<std::size_t>(), 8 * uvs);
  EXPECT_TRUE(fs::exists(dir / gltf["images"][0]["uri"].get<std::string>()));
  const std::size_t uvAt = gltf["bufferViews"][1]["byteOffset"];
  const uint32_t segments = 8, per = (segments + 1) * (segments + 1);
  ASSERT_EQ(vertices, painted.base.quads.size() * per);
  std::size_t checked = 0;
  for (uint32_t f = 0; f < painted.base.quads.size(); ++f)
    for (uint32_t b = 0; b <= segments; ++b)
      for (uint32_t a = 0; a <= segments; ++a) {
        float uv[2];
        std::memcpy(uv, buffer.data() + uvAt + 8 * (std::size_t(f) * per + b * (segments + 1) + a), 8);
        ASSERT_GE(uv[0], 0.0f);
        ASSERT_LE(uv[1], 1.0f);
        // (a / 8, b / 8) is texel (4a, 4b) at resolution 32: its pixel holds its word.
        const int x = int(std::floor(uv[0] * float(atlas.width))), y = int(std::floor(uv[1] * float(atlas.height)));
        const uint32_t word = paintWord(*painted.paint, f, a * painted.paint->resolution / segments,
                                        b * painted.paint->resolution / segments);
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(atlas.rgba[(std::size_t(y) * atlas.width + std::size_t(x)) * 4 + std::size_t(c)],
                    uint8_t((word >> (8 * c)) & 255u));
        checked += word != 0;
      }
  EXPECT_GT(checked, 20u);
  // The OBJ names its material file, which names the image.
  std::ifstream obj(dir / "painted.obj"), mtl(dir / "painted.mtl");
  std::stringstream objText, mtlText;
  objText << obj.rdbuf();
  mtlText << mtl.rdbuf();
  EXPECT_NE(objText.str().find("mtllib painted.mtl"), std::string::npos);
  EXPECT_NE(mtlText.str().find("map_Kd atlas.exr"), std::string::npos);
}

TEST_F(PaintCli, BadInputsGiveOneLineAndNoOutput) {
  const fs::path dir = outputDir("errors");
  const fs::path out = dir / "out.cubist";
  const auto refused = [&](const std::vector<std::string>& args, const std::string& expected) {
    const test::ProcessResult run = paint(args);
    EXPECT_EQ(run.exitCode, 1) << run.output;
    EXPECT_NE(run.output.find(expected), std::string::npos) << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
    EXPECT_TRUE(fs::is_empty(dir)) << "output left behind for: " << run.output;
  };
  refused({kSample.string(), "--script", kScript.string(), "-o", out.string()},
          "needs the asset's polycube (chunk PCUB); give the polycube");
  refused({kSample.string(), "--polycube", (fs::path(CUBIST_CONTENT_DIR) / "3holes.polycube.json").string(), "-o",
           out.string()},
          "is not the base mesh of");
  refused({kSample.string(), "--atlas", (dir / "a.png").string()}, "has no paint to export");
  refused({kSample.string(), "--polycube", kPolycube.string(), "--script", kScript.string(), "-o", out.string(), "--atlas",
           (dir / "a.tga").string()},
          "the atlas is written as .png or .exr");
}

}  // namespace
}  // namespace cubist
