// The paint chunk PANT and the polycube chunk PCUB: round trip, assets without them, shared
// texels, and refusal of damaged or inconsistent ones (asset.h, paint_sampling.h,
// docs/asset-format.md).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <glm/vec2.hpp>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"
#include "cubist/engine/paint_sampling.h"

namespace cubist {
namespace {

using test::ChunkDamage;
using test::expectEachDamageRefused;
using test::gridAsset;
using test::storeU32;
using test::withoutChunks;

constexpr uint32_t kGrid = 4, kRes = 8;

// One word per point of the grid's plane at texel spacing (X, Y in texels from the grid's
// corner): shared texels agree because they are the same point. Zero on the first row and
// column of faces, which are therefore stored as unpainted.
uint32_t patternWord(uint32_t X, uint32_t Y) {
  if (X <= kRes || Y <= kRes) return 0;
  return 0xff000000u | ((X * 37u) & 255u) | (((Y * 53u) & 255u) << 8) | (((X + Y) & 255u) << 16);
}

Asset paintedAsset() {
  Asset asset = gridAsset(kGrid);
  AssetPaint& paint = asset.paint.emplace();
  paint.resolution = kRes;
  for (uint32_t f = 0; f < asset.base.quads.size(); ++f) {
    const uint32_t fx = f % kGrid, fy = f / kGrid;
    if (fx == 0 || fy == 0) {
      paint.faceOffset.push_back(paint_sampling::kCubistNoPaint);
      continue;
    }
    paint.faceOffset.push_back(uint32_t(paint.texels.size()));
    for (uint32_t j = 0; j <= kRes; ++j)
      for (uint32_t i = 0; i <= kRes; ++i) paint.texels.push_back(patternWord(fx * kRes + i, fy * kRes + j));
  }
  AssetPolycube& p = asset.polycube.emplace();
  for (const glm::vec3& x : asset.base.positions) p.positions.push_back(glm::round(x * 7.0f));
  for (uint32_t s = 0; s < 97; ++s) p.squareCell.push_back({int(s % 5), int(s / 5), -int(s % 3)});
  return asset;
}

TEST(AssetPaint, RoundTrip) {
  const Asset asset = paintedAsset();
  const Asset decoded = decodeAsset(encodeAsset(asset), "paint.cubist");
  ASSERT_TRUE(decoded.paint && decoded.polycube);
  EXPECT_EQ(decoded.paint->resolution, kRes);
  EXPECT_EQ(decoded.paint->faceOffset, asset.paint->faceOffset);
  EXPECT_EQ(decoded.paint->texels, asset.paint->texels);
  EXPECT_EQ(decoded.polycube->positions, asset.polycube->positions);
  EXPECT_EQ(decoded.polycube->squareCell, asset.polycube->squareCell);
  // An unpainted face reads 0; a painted one its word, and its bilinear colour at a texel.
  EXPECT_EQ(paintWord(*decoded.paint, 0, 3, 3), 0u);
  const uint32_t f = kGrid + 1;
  EXPECT_EQ(paintWord(*decoded.paint, f, 2, 5), patternWord(kRes + 2, kRes + 5));
  const glm::vec4 c = samplePaint(*decoded.paint, f, 2.0f / kRes, 5.0f / kRes);
  EXPECT_EQ(c, paint_sampling::cubistPremultipliedPaint(patternWord(kRes + 2, kRes + 5)));
}

TEST(AssetPaint, AnAssetWithoutPaintStillLoads) {
  const std::vector<uint8_t> bytes = withoutChunks(encodeAsset(paintedAsset()), {"PANT", "PCUB"});
  const Asset decoded = decodeAsset(bytes, "old.cubist");
  EXPECT_FALSE(decoded.paint.has_value());
  EXPECT_FALSE(decoded.polycube.has_value());
}

// Every edge texel names the first face that holds the same point, and the two are the same
// point of the grid's plane.
TEST(AssetPaint, SharedTexelsAreTheSamePoint) {
  const Asset asset = gridAsset(kGrid);
  const std::vector<uint32_t> owners = paintTexelOwners(asset.base, kRes);
  const uint32_t per = (kRes + 1) * (kRes + 1);
  const auto point = [&](uint32_t t) {
    const uint32_t f = t / per, i = t % per % (kRes + 1), j = t % per / (kRes + 1);
    return glm::uvec2((f % kGrid) * kRes + i, (f / kGrid) * kRes + j);
  };
  std::size_t shared = 0;
  for (uint32_t t = 0; t < owners.size(); ++t) {
    EXPECT_EQ(point(t), point(owners[t])) << "texel " << t;
    EXPECT_LE(owners[t], t);
    shared += owners[t] != t;
  }
  // Interior edges: 2 * kGrid * (kGrid - 1) edges of kRes - 1 texels; vertices: each inner
  // vertex 3 extra, each inner border vertex 1.
  const std::size_t edges = 2 * kGrid * (kGrid - 1) * (kRes - 1);
  const std::size_t vertices = 3 * (kGrid - 1) * (kGrid - 1) + 4 * (kGrid - 1);
  EXPECT_EQ(shared, edges + vertices);
}

TEST(AssetPaint, DamageIsRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(paintedAsset());
  const uint32_t faces = kGrid * kGrid, per = (kRes + 1) * (kRes + 1);
  // Face 5 is the first painted face; its texel (0, 3) lies on edge 3, shared with face 4.
  const std::size_t firstTexel = 4 * (2 + faces);
  const ChunkDamage damages[] = {
      {"PANT", [](std::vector<uint8_t>& p) { storeU32(p, 0, 6); }, "invalid resolution"},
      {"PANT", [](std::vector<uint8_t>& p) { storeU32(p, 0, 512); }, "invalid resolution"},
      {"PANT", [](std::vector<uint8_t>& p) { storeU32(p, 8 + 4 * 5, 2); }, "invalid face flag"},
      {"PANT", [](std::vector<uint8_t>& p) { storeU32(p, 8 + 4 * 5, 0); }, "wrong size"},
      {"PANT", [](std::vector<uint8_t>& p) { storeU32(p, 4, faces - 1); }, "wrong size"},
      {"PANT", [](std::vector<uint8_t>& p) { storeU32(p, 4, 0x7fffffffu); }, "truncated"},
      {"PANT", [](std::vector<uint8_t>& p) { p.resize(p.size() - 4); }, "wrong size"},
      {"PANT", [](std::vector<uint8_t>& p) { p.resize(6); }, "whole number"},
      {"PANT", [&](std::vector<uint8_t>& p) { storeU32(p, firstTexel + 4 * (3 * (kRes + 1)), 0xff123456u); },
       "paint differs across a shared edge or vertex"},
      // A corner of face 5 (its texel (R, R)) is shared by three other faces.
      {"PANT", [&](std::vector<uint8_t>& p) { storeU32(p, firstTexel + 4 * (per - 1), 0x01020304u); },
       "paint differs across a shared edge or vertex"},
      {"PCUB", [](std::vector<uint8_t>& p) { storeU32(p, 0, 3); }, "wrong size"},
      // Three cells, but the grid's quads name squares up to 6.
      {"PCUB", [](std::vector<uint8_t>& p) { p.resize(8 + 12 * (kGrid + 1) * (kGrid + 1) + 12 * 3); storeU32(p, 4, 3); },
       "names a square the polycube chunk lacks"},
      {"PCUB", [](std::vector<uint8_t>& p) { storeU32(p, 8 + 4, 0x7fc00000u); }, "polycube point 0 is not finite"},
      {"PCUB", [](std::vector<uint8_t>& p) { p.resize(4); }, "truncated"},
  };
  expectEachDamageRefused(bytes, damages);
  // A whole painted face dropped (its flag cleared, its words removed) leaves its neighbours'
  // shared texels without their partner.
  const std::vector<uint8_t> dropped = test::rewrite(bytes, [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
    if (tag.str() == "PANT") {
      storeU32(p, 8 + 4 * 5, 0);
      p.erase(p.begin() + std::ptrdiff_t(firstTexel), p.begin() + std::ptrdiff_t(firstTexel + 4 * per));
    }
    return true;
  });
  test::expectRefusedWith(dropped, "paint differs across a shared edge or vertex");
}

}  // namespace
}  // namespace cubist
