// The runtime's CPU-side pieces (draw mesh, camera) and its offscreen renderer in-process
// on lavapipe, with validation on.
#include <algorithm>
#include <cstdlib>
#include <set>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "camera.h"
#include "cubist/engine/error.h"
#include "cubist/runtime/view.h"
#include "draw_mesh.h"
#include "image_compare.h"
#include "runtime_test_support.h"
#include "window_controls.h"

namespace cubist::test {
namespace {

Asset unitCube() {
  Asset a;
  for (int i = 0; i < 8; ++i) a.base.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // CCW seen from outside.
  a.base.quads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  a.base.quadSquare = {0, 1, 2, 3, 4, 5};
  return a;
}

TEST(DrawMesh, CubeHasTwoTrianglesPerQuadAndEachEdgeOnce) {
  runtime::DrawMesh mesh = runtime::buildDrawMesh(unitCube());
  EXPECT_EQ(mesh.triangles.size(), 36u);
  EXPECT_EQ(mesh.edges.size(), 24u);  // 12 edges, two points each; no diagonals
  for (std::size_t i = 0; i < mesh.edges.size(); i += 2)  // cube edges are axis-aligned
    EXPECT_EQ(glm::length(mesh.edges[i] - mesh.edges[i + 1]), 1.0f);
  EXPECT_EQ(mesh.center, glm::vec3(0.5f));
  EXPECT_NEAR(mesh.radius, std::sqrt(0.75f), 1e-6f);
  for (const runtime::SurfaceVertex& v : mesh.triangles)  // flat normals point outward
    EXPECT_GT(glm::dot(v.normal, v.position - mesh.center), 0.0f);
}

TEST(DrawMesh, RejectsInconsistentBaseMesh) {
  Asset badIndex = unitCube();
  badIndex.base.quads[3][2] = 8;
  EXPECT_THROW(runtime::buildDrawMesh(badIndex), InputError);
  Asset badSquares = unitCube();
  badSquares.base.quadSquare.pop_back();
  EXPECT_THROW(runtime::buildDrawMesh(badSquares), InputError);
  EXPECT_THROW(runtime::buildDrawMesh(Asset{}), InputError);
}

TEST(Camera, FramingKeepsTheBoundingSphereInView) {
  for (float aspect : {0.5f, 1.0f, 2.0f}) {
    runtime::OrbitCamera camera{glm::vec3(1, 2, 3), 30.0f, 20.0f, runtime::framingDistance(2.0f, aspect)};
    glm::mat4 vp = runtime::viewProjection(camera, aspect, 2.0f);
    float extreme = 0.0f;
    for (int i = 0; i < 400; ++i) {  // points spread over the sphere
      float z = -1.0f + 2.0f * (static_cast<float>(i) + 0.5f) / 400.0f;
      float phi = 2.39996f * static_cast<float>(i);
      glm::vec3 dir(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
      glm::vec4 clip = vp * glm::vec4(camera.target + 2.0f * dir, 1.0f);
      glm::vec3 ndc = glm::vec3(clip) / clip.w;
      EXPECT_LE(std::abs(ndc.x), 1.0f);
      EXPECT_LE(std::abs(ndc.y), 1.0f);
      EXPECT_GE(ndc.z, 0.0f);
      EXPECT_LE(ndc.z, 1.0f);
      extreme = std::max({extreme, std::abs(ndc.x), std::abs(ndc.y)});
    }
    EXPECT_GT(extreme, 0.8f) << "the sphere should nearly fill the view at aspect " << aspect;
  }
}

class Offscreen : public ::testing::Test {
protected:
  static void SetUpTestSuite() { useTemporaryRuntimeDir(); }
  runtime::RgbaImage render(const runtime::RenderOptions& options) {
    runtime::ValidationLog log;
    runtime::GpuOptions gpu;
    gpu.validation = true;
    gpu.log = &log;
    runtime::RgbaImage image = runtime::renderOffscreen(lShapeAsset(), options, gpu);
    for (const std::string& m : log.messages) ADD_FAILURE() << m;
    return image;
  }
  static uint32_t pixel(const runtime::RgbaImage& im, uint32_t x, uint32_t y) {
    const uint8_t* p = &im.pixels[(std::size_t{y} * im.width + x) * 4];
    return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
  }
};

TEST_F(Offscreen, ObjectIsFramedOnTheBackground) {
  for (bool base : {true, false}) {
  SCOPED_TRACE(base ? "base mesh" : "ACC surface");
  runtime::RenderOptions options;
  options.width = 256;
  options.height = 192;
  options.base = base;
  runtime::RgbaImage image = render(options);
  ASSERT_EQ(image.pixels.size(), 256u * 192u * 4u);
  const uint32_t background = pixel(image, 0, 0);
  EXPECT_EQ(pixel(image, 255, 191), background);
  EXPECT_EQ(background >> 24, 255u) << "opaque";
  uint32_t minX = image.width, maxX = 0, minY = image.height, maxY = 0;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x)
      if (pixel(image, x, y) != background) {
        minX = std::min(minX, x), maxX = std::max(maxX, x);
        minY = std::min(minY, y), maxY = std::max(maxY, y);
      }
  ASSERT_LT(minX, maxX) << "nothing was drawn";
  // The framed bounding sphere fills most of the shorter side, and the object sits in it.
  EXPECT_GT(maxY - minY, image.height / 3);
  EXPECT_GT(minX, 0u);
  EXPECT_LT(maxX, image.width - 1);
  }
}

TEST_F(Offscreen, PatchColoursAndWireframeChangeOnlyWhatTheyShould) {
  runtime::RenderOptions options;
  options.width = options.height = 200;
  options.base = true;
  runtime::RgbaImage shaded = render(options);
  options.color = runtime::ColorMode::Patches;
  runtime::RgbaImage patches = render(options);
  options.wireframe = true;
  runtime::RgbaImage wired = render(options);

  const uint32_t background = pixel(shaded, 0, 0);
  std::set<uint32_t> shadedColours, patchColours;
  std::size_t object = 0, wireChanged = 0;
  for (uint32_t y = 0; y < 200; ++y)
    for (uint32_t x = 0; x < 200; ++x) {
      if (pixel(shaded, x, y) == background) continue;
      ++object;
      shadedColours.insert(pixel(shaded, x, y));
      patchColours.insert(pixel(patches, x, y));
      wireChanged += pixel(patches, x, y) != pixel(wired, x, y);
    }
  // Flat shading: one colour per visible face orientation; patches: one per square.
  EXPECT_LE(shadedColours.size(), 6u);
  EXPECT_GE(patchColours.size(), 8u);
  // Lines cover some of the object but far from all of it (no triangle diagonals).
  EXPECT_GT(wireChanged, object / 50);
  EXPECT_LT(wireChanged, object / 3);
}

// The ACC surface of the same asset: smooth (many shades where the base mesh has six), inside
// the base mesh's silhouette (a Catmull-Clark limit lies inside its control hull), and its
// colour modes and wireframe change what they should.
TEST_F(Offscreen, AccSurfaceIsSmoothAndInsideTheBaseMesh) {
  runtime::RenderOptions options;
  options.width = options.height = 200;
  options.base = true;
  runtime::RgbaImage base = render(options);
  options.base = false;
  runtime::RgbaImage shaded = render(options);
  options.color = runtime::ColorMode::Irregular;
  runtime::RgbaImage irregular = render(options);
  options.color = runtime::ColorMode::Normals;
  runtime::RgbaImage normals = render(options);
  options.color = runtime::ColorMode::Shaded;
  options.wireframe = true;
  runtime::RgbaImage wired = render(options);

  const uint32_t background = pixel(base, 0, 0);
  std::set<uint32_t> shadedColours, irregularColours;
  std::size_t baseObject = 0, accObject = 0, outside = 0, wireChanged = 0, normalsDiffer = 0;
  for (uint32_t y = 0; y < 200; ++y)
    for (uint32_t x = 0; x < 200; ++x) {
      const bool inBase = pixel(base, x, y) != background, inAcc = pixel(shaded, x, y) != background;
      baseObject += inBase;
      accObject += inAcc;
      outside += inAcc && !inBase;
      if (!inAcc) continue;
      shadedColours.insert(pixel(shaded, x, y));
      irregularColours.insert(pixel(irregular, x, y) & 0xffffffu);
      wireChanged += pixel(shaded, x, y) != pixel(wired, x, y);
      normalsDiffer += pixel(shaded, x, y) != pixel(normals, x, y);
    }
  EXPECT_GT(shadedColours.size(), 50u) << "smooth shading";
  EXPECT_LT(accObject, baseObject);
  EXPECT_GT(accObject, baseObject / 2);
  EXPECT_LT(outside, accObject / 200) << "the limit surface stays within the base mesh's silhouette";
  EXPECT_GT(wireChanged, accObject / 20);
  EXPECT_GT(normalsDiffer, accObject * 9 / 10);
  EXPECT_GT(irregularColours.size(), 30u);
}

TEST_F(Offscreen, UniformLevelsAndSpacingsDrawTheSameSurface) {
  runtime::RenderOptions options;
  options.width = options.height = 160;
  options.tess.uniformLevel = 12.0f;
  options.tess.spacing = runtime::TessSpacing::Equal;
  runtime::RgbaImage equal = render(options);
  options.tess.spacing = runtime::TessSpacing::FractionalOdd;
  options.tess.uniformLevel = 11.5f;
  runtime::RgbaImage odd = render(options);
  options.tess.uniformLevel = 2.0f;
  runtime::RgbaImage coarse = render(options);
  std::size_t differ = 0, differCoarse = 0;
  for (uint32_t y = 0; y < 160; ++y)
    for (uint32_t x = 0; x < 160; ++x) {
      differ += pixel(equal, x, y) != pixel(odd, x, y);
      differCoarse += pixel(equal, x, y) != pixel(coarse, x, y);
    }
  EXPECT_GT(differCoarse, 3 * differ) << "level 12 and 11.5 are nearly the same picture; level 2 is not";
}


// The golden comparison applies the tolerance it states: a few stray pixels pass, more than
// the failing fraction fails, and so does a faint tint over the whole image.
TEST(GoldenComparison, AppliesTheFailingFractionAndTheMeanError) {
  using runtime::RgbaImage, runtime::writePng;
  RgbaImage golden{100, 100, std::vector<uint8_t>(100 * 100 * 4, 128)};
  for (std::size_t i = 3; i < golden.pixels.size(); i += 4) golden.pixels[i] = 255;  // opaque: PNG stores it as is
  const std::filesystem::path dir = runtimeOutputDir() / "golden-comparison";
  std::filesystem::create_directories(dir);
  writePng(dir / "golden.png", golden);
  int run = 0;  // a new file each time: OpenImageIO caches images by name
  const auto compareWith = [&](const RgbaImage& actual) {
    const std::filesystem::path path = dir / ("actual-" + std::to_string(++run) + ".png");
    writePng(path, actual);
    return compareToGolden(path, dir / "golden.png", ImageTolerance{}, dir, "comparison");
  };
  RgbaImage actual = golden;
  EXPECT_TRUE(compareWith(actual).passed);
  for (int pixel = 0; pixel < 40; ++pixel) actual.pixels[std::size_t(pixel) * 4 * 97] = 255;  // 0.4% of the pixels
  const ImageComparison stray = compareWith(actual);
  EXPECT_TRUE(stray.passed) << stray.summary;
  for (int pixel = 40; pixel < 60; ++pixel) actual.pixels[std::size_t(pixel) * 4 * 97] = 255;  // 0.6%
  EXPECT_FALSE(compareWith(actual).passed);
  RgbaImage tinted = golden;
  for (std::size_t i = 0; i < tinted.pixels.size(); ++i)
    if (i % 4 != 3) tinted.pixels[i] += 2;  // each channel under the pixel threshold
  const ImageComparison tint = compareWith(tinted);
  EXPECT_FALSE(tint.passed) << tint.summary;
}

}  // namespace
}  // namespace cubist::test

namespace cubist::runtime {
namespace {

TEST(WindowControls, MorphKeysPickATargetAndStepItsWeight) {
  Asset asset;
  for (const char* name : {"wide", "tall", "thin"}) asset.morphTargets.push_back({name, {}, std::nullopt});
  const std::vector<MorphWeight> targets = windowMorphTargets(asset, {{"tall", 0.5f}});
  ASSERT_EQ(targets.size(), 3u);  // --morph's first, then the others at 0
  EXPECT_EQ(targets[0].name, "tall");
  EXPECT_EQ(targets[1].name, "wide");
  EXPECT_EQ(targets[2].name, "thin");
  EXPECT_EQ(targets[1].weight, 0.0f);

  Controls c;
  for (const MorphWeight& t : targets) c.morphNames.push_back(t.name);
  c.morphWeights = {0.5f, 0.0f, 0.0f, 0.0f};
  applyKey(c, ControlKey::MorphMore);
  EXPECT_FLOAT_EQ(c.morphWeights[0], 0.6f);
  applyKey(c, ControlKey::MorphTarget2);
  EXPECT_EQ(c.activeMorph, 1);
  for (int i = 0; i < 15; ++i) applyKey(c, ControlKey::MorphMore);
  EXPECT_EQ(c.morphWeights[1], 1.0f);  // clamped, and exactly 1 after the rounding
  applyKey(c, ControlKey::MorphLess);
  EXPECT_FLOAT_EQ(c.morphWeights[1], 0.9f);
  applyKey(c, ControlKey::MorphTarget4);  // there is no fourth target
  EXPECT_EQ(c.activeMorph, 1);
  const std::string title = windowTitle(c, 12.0);
  EXPECT_NE(title.find("tall=0.6 *wide=0.9 thin=0.0"), std::string::npos) << title;
  EXPECT_NE(title.find("12.0 ms"), std::string::npos) << title;
}

TEST(WindowControls, ToggleKeysRespectWhatTheAssetHas) {
  Controls c;
  c.hasDisplacement = false;
  applyKey(c, ControlKey::Displacement);
  EXPECT_TRUE(c.displacement);  // nothing to switch off
  c.canTessellate = false;
  applyKey(c, ControlKey::BaseMesh);
  EXPECT_FALSE(c.base);
  applyKey(c, ControlKey::Wireframe);
  EXPECT_TRUE(c.wireframe);
  c.tess.uniformLevel = 64.0f;
  applyKey(c, ControlKey::Finer);
  EXPECT_EQ(*c.tess.uniformLevel, 64.0f);
  applyKey(c, ControlKey::Coarser);
  EXPECT_EQ(*c.tess.uniformLevel, 63.0f);
  Controls none;
  applyKey(none, ControlKey::MorphMore);  // no targets: no weight changes
  EXPECT_EQ(none.morphWeights, glm::vec4(0.0f));
  EXPECT_EQ(windowTitle(none, 1.0).find('='), std::string::npos);
  ASSERT_TRUE(none.tess.cull && none.statistics);  // both on at the start
  applyKey(none, ControlKey::Culling);
  applyKey(none, ControlKey::Statistics);
  EXPECT_FALSE(none.tess.cull);
  EXPECT_FALSE(none.statistics);
}

TEST(WindowControls, HeatMapKeysNeedHeatMapsAndShowTheLegend) {
  Controls c;  // an asset without heat maps: C cycles the four colourings, H does nothing
  for (int i = 0; i < 4; ++i) applyKey(c, ControlKey::NextColor);
  EXPECT_EQ(c.color, ColorMode::Shaded);
  applyKey(c, ControlKey::NextHeatMap);
  EXPECT_EQ(c.color, ColorMode::Shaded);
  c.hasHeatMaps = true;
  c.legends = {{"angle", "viridis", "angle distortion", 1.0, 1.5, {{1.0, "1.0"}, {1.5, "1.5"}}, 1.0, 5.9},
               {"area", "RdBu", "area ratio", 0.5, 2.0, {{0.5, "0.5x"}, {2.0, "2x"}}, 0.15, 14.3},
               {"distance", "viridis", "distance", 0.0, 0.005, {{0.0, "0%"}, {0.005, "0.5%"}}, 0.0, 0.00265}};
  applyKey(c, ControlKey::NextHeatMap);
  EXPECT_EQ(c.color, ColorMode::Angle);
  applyKey(c, ControlKey::NextHeatMap);
  EXPECT_EQ(c.color, ColorMode::Area);
  applyKey(c, ControlKey::NextColor);
  EXPECT_EQ(c.color, ColorMode::Distance);
  applyKey(c, ControlKey::NextColor);
  EXPECT_EQ(c.color, ColorMode::Shaded);  // all seven, then round again
  c.color = ColorMode::Area;
  EXPECT_NE(windowTitle(c, 1.0).find("area distortion"), std::string::npos) << windowTitle(c, 1.0);
  FrameStats stats;
  std::string lines;
  for (const std::string& line : statisticsLines(c, &stats)) lines += line + "\n";
  EXPECT_NE(lines.find("heat map: area ratio, RdBu: 0.5x 2x"), std::string::npos) << lines;
  EXPECT_NE(lines.find("this asset: 0.15 to 14.3"), std::string::npos) << lines;
  EXPECT_EQ(lines.find("angle distortion"), std::string::npos) << "only the drawn map's legend";
}

TEST(WindowControls, PaintIsOfferedWhereTheAssetHasIt) {
  Controls c;  // no heat maps, paint: C goes from normals to paint, then round again
  c.hasPaint = true;
  c.color = ColorMode::Normals;
  applyKey(c, ControlKey::NextColor);
  EXPECT_EQ(c.color, ColorMode::Paint);
  EXPECT_NE(windowTitle(c, 1.0).find("paint"), std::string::npos) << windowTitle(c, 1.0);
  applyKey(c, ControlKey::NextColor);
  EXPECT_EQ(c.color, ColorMode::Shaded);
  c.hasHeatMaps = true;  // with heat maps too: after the distance map
  c.color = ColorMode::Distance;
  applyKey(c, ControlKey::NextColor);
  EXPECT_EQ(c.color, ColorMode::Paint);
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// The overlay's text: every number FrameStats holds, with the tessellation and culling, and
// honest about culling that is asked for but not done.
TEST(WindowControls, StatisticsLinesShowTheFrameAndTheSettings) {
  Controls c;
  c.canCull = true;
  c.tess.uniformLevel = 8.0f;
  c.tess.spacing = TessSpacing::Equal;
  FrameStats stats;
  stats.regularPatches = 13;
  stats.gregoryPatches = 1187;
  stats.patchesCulled = 400;
  stats.drawCalls = 7;
  stats.deviceCounts = true;
  stats.evaluatedVertices = 1234567;
  stats.triangles = 2048000;
  stats.deviceBytes = 3u << 20;
  stats.frameSeconds = 0.020;
  std::string text = joined(statisticsLines(c, &stats));
  for (const char* expected : {"frame: 20.00 ms, 50.0 fps", "patches: 1,200 (13 Regular, 1,187 Gregory)",
                               "drawn 800, culled 400", "evaluated vertices: 1,234,567", "triangles: 2,048,000",
                               "draw calls: 7", "device memory: 3.00 MiB", "tessellation: level 8 (equal)",
                               "culling: on\n"})
    EXPECT_NE(text.find(expected), std::string::npos) << expected << " in\n" << text;
  EXPECT_EQ(text.find("Regular share"), std::string::npos) << text;  // only with --color irregular
  c.color = ColorMode::Irregular;
  EXPECT_NE(joined(statisticsLines(c, &stats)).find("Regular share: 1%"), std::string::npos);
  c.color = ColorMode::Shaded;

  c.tess.uniformLevel.reset();
  c.tess.pixelsPerSegment = 12.0f;
  c.tess.spacing = TessSpacing::FractionalOdd;
  c.morphWeights = {0.5f, 0.0f, 0.0f, 0.0f};
  stats.deviceCounts = false;
  text = joined(statisticsLines(c, &stats));
  EXPECT_NE(text.find("tessellation: 12.0 px/edge (fractional-odd)"), std::string::npos) << text;
  EXPECT_NE(text.find("culling: on (paused: morph blend)"), std::string::npos) << text;
  EXPECT_NE(text.find("device counts: none"), std::string::npos) << text;
  EXPECT_EQ(text.find("triangles:"), std::string::npos) << text;
  c.canCull = false;
  EXPECT_NE(joined(statisticsLines(c, &stats)).find("culling: on (asset has no bounds)"), std::string::npos);
  c.tess.cull = false;
  EXPECT_NE(joined(statisticsLines(c, &stats)).find("culling: off"), std::string::npos);

  stats.deviceCounts = true;
  c.wireframe = true;  // the query then counts the wireframe pass too
  EXPECT_NE(joined(statisticsLines(c, &stats)).find("primitives: 2,048,000 (wireframe too)"), std::string::npos);

  c.base = true;  // the base mesh: no patch lines, no tessellation
  text = joined(statisticsLines(c, &stats));
  EXPECT_NE(text.find("base mesh"), std::string::npos) << text;
  EXPECT_EQ(text.find("patches:"), std::string::npos) << text;
  EXPECT_EQ(text.find("tessellation"), std::string::npos) << text;
  EXPECT_EQ(statisticsLines(c, nullptr).size(), 1u);  // before the first frame's counts
}

}  // namespace
}  // namespace cubist::runtime
