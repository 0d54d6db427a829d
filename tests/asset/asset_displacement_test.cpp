// The displacement chunks (DHDR, DTIL, DMAP, NMAP): round trips, refusal of damaged or
// inconsistent ones, and the engine's half-float conversion and CPU sampling.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"
#include "cubist/engine/displacement_sampling.h"

namespace cubist {
namespace {

namespace ds = displacement_sampling;
using test::expectWellFormedMessage;
using test::gridAsset;
using test::refusal;
using test::rewrite;
using test::storeU32;

using test::displacedAsset;

void expectSameDisplacement(const Asset& a, const Asset& b) {
  ASSERT_EQ(a.displacement.has_value(), b.displacement.has_value());
  if (!a.displacement) return;
  const AssetDisplacement &x = *a.displacement, &y = *b.displacement;
  EXPECT_EQ(x.mode, y.mode);
  EXPECT_EQ(x.tileSize, y.tileSize);
  ASSERT_EQ(x.tiles.size(), y.tiles.size());
  for (std::size_t i = 0; i < x.tiles.size(); ++i)
    EXPECT_EQ(0, std::memcmp(&x.tiles[i], &y.tiles[i], sizeof(DisplacementTile))) << "tile " << i;
  for (const auto& [s, t] : {std::pair{&x.displacement, &y.displacement}, std::pair{&x.normals, &y.normals}}) {
    EXPECT_EQ(s->layerSize, t->layerSize);
    EXPECT_EQ(s->layers, t->layers);
    EXPECT_EQ(s->channels, t->channels);
    EXPECT_EQ(s->levels, t->levels);
  }
}

TEST(AssetDisplacement, RoundTripVectorAndNormal) {
  for (const DisplacementMode mode : {DisplacementMode::Vector, DisplacementMode::Normal}) {
    const Asset asset = displacedAsset(3, 4, 32, mode);
    const Asset decoded = decodeAsset(encodeAsset(asset), "disp.cubist");
    test::expectSameAsset(asset, decoded);
    expectSameDisplacement(asset, decoded);
  }
}

TEST(AssetDisplacement, ManyLayers) {
  const Asset asset = displacedAsset(10, 8, 32, DisplacementMode::Vector);
  ASSERT_GT(asset.displacement->displacement.layers, 1u);
  expectSameDisplacement(asset, decodeAsset(encodeAsset(asset), "layers.cubist"));
}

TEST(AssetDisplacement, AssetWithoutDisplacementHasNoDisplacementChunks) {
  const std::vector<uint8_t> bytes = encodeAsset(gridAsset(2));
  for (const Chunk& chunk : parseChunkFile(bytes, "x", kAssetFormatVersion))
    EXPECT_NE(chunk.tag.str()[0], 'D') << chunk.tag.str();
  EXPECT_FALSE(decodeAsset(bytes, "x").displacement.has_value());
}

TEST(AssetDisplacement, MissingChunkOfTheGroupIsRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(displacedAsset(3, 4, 32, DisplacementMode::Vector));
  for (const ChunkTag dropped : {chunkTag("DHDR"), chunkTag("DTIL"), chunkTag("DMAP"), chunkTag("NMAP")}) {
    const std::string message =
        refusal(rewrite(bytes, [&](const ChunkTag& tag, std::vector<uint8_t>&) { return !(tag == dropped); }));
    expectWellFormedMessage(message);
    std::string expected = dropped.str();
    expected.append("' is missing");
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

TEST(AssetDisplacement, InconsistentChunksAreRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(displacedAsset(3, 4, 32, DisplacementMode::Vector));
  struct Case {
    const char* tag;
    std::function<void(std::vector<uint8_t>&)> edit;
    const char* expected;
  };
  const Case cases[] = {
      {"DHDR", [](auto& p) { storeU32(p, 0, 7); }, "mode is unknown"},
      {"DHDR", [](auto& p) { storeU32(p, 4, 3); }, "tile size is invalid"},
      {"DHDR", [](auto& p) { storeU32(p, 0, 1); }, "wrong channel count"},
      {"DTIL", [](auto& p) { p.resize(p.size() - 32); }, "tiles do not match the quads"},
      {"DTIL", [](auto& p) { storeU32(p, 32 + 16, 15); }, "wrong edge flags"},
      {"DTIL", [](auto& p) { storeU32(p, 32 + 4, 0); }, "offset that does not match"},
      {"DTIL", [](auto& p) { storeU32(p, 32 + 4, 0); storeU32(p, 32 + 24, 0); storeU32(p, 32 + 28, 0); },
       "shares its slot"},
      {"DTIL", [](auto& p) { storeU32(p, 4, 10000); }, "does not fit its layer"},
      {"DTIL", [](auto& p) { storeU32(p, 0, 3); }, "does not match the arrays"},
      {"DMAP", [](auto& p) { p.resize(p.size() - 2); }, "has the wrong size"},
      {"DMAP", [](auto& p) { p.resize(p.size() - 1); }, "not a whole number"},
      {"DMAP", [](auto& p) { storeU32(p, 0, 48); }, "invalid layer size"},
      {"DMAP", [](auto& p) { storeU32(p, 12, 3); }, "full mip chain"},
      {"DMAP", [](auto& p) { p[16] = 0x00; p[17] = 0x7c; }, "not finite"},
      {"NMAP", [](auto& p) { storeU32(p, 4, 0); }, "invalid layer count"},
      {"NMAP", [](auto& p) { p.resize(10); }, "no texture header"},
  };
  for (const Case& c : cases) {
    const std::string message = refusal(rewrite(bytes, [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
      if (tag.str() == c.tag) c.edit(p);
      return true;
    }));
    expectWellFormedMessage(message);
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.tag << ": " << message;
  }
}

TEST(HalfFloat, EveryHalfRoundTrips) {
  for (uint32_t h = 0; h <= 0xffffu; ++h) {
    const float f = halfToFloat(uint16_t(h));
    if (std::isnan(f)) {
      EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(f)))) << h;
      continue;
    }
    EXPECT_EQ(floatToHalf(f), h) << h;
  }
}

TEST(HalfFloat, RoundsToNearestEven) {
  EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(floatToHalf(1.0f + 0x1p-11f), 0x3c00);        // halfway, down to even
  EXPECT_EQ(floatToHalf(1.0f + 3 * 0x1p-11f), 0x3c02);    // halfway, up to even
  EXPECT_EQ(floatToHalf(1.0f + 0x1p-11f + 0x1p-20f), 0x3c01);
  EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
  EXPECT_EQ(floatToHalf(65519.0f), 0x7bff);
  EXPECT_EQ(floatToHalf(65520.0f), 0x7c00);  // rounds to infinity
  EXPECT_EQ(floatToHalf(-std::numeric_limits<float>::infinity()), 0xfc00);
  EXPECT_EQ(floatToHalf(0x1p-24f), 0x0001);
  EXPECT_EQ(floatToHalf(0x1p-25f), 0x0000);             // halfway to the even zero
  EXPECT_EQ(floatToHalf(0x1p-25f * 1.5f), 0x0001);
  EXPECT_EQ(floatToHalf(3 * 0x1p-25f), 0x0002);         // 1.5 ulp: up to even
  EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
  EXPECT_EQ(floatToHalf(0x1p-14f - 0x1p-25f), 0x0400);  // the largest subnormal rounds up
  EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(std::numeric_limits<float>::quiet_NaN()))));
}

#if defined(__FLT16_MAX__)
TEST(HalfFloat, AgreesWithTheCompilersFloat16) {
  for (uint64_t bits = 0; bits <= 0xffffffffull; bits += 4093) {
    const float f = std::bit_cast<float>(uint32_t(bits));
    if (std::isnan(f)) continue;
    const auto expected = std::bit_cast<uint16_t>(static_cast<_Float16>(f));
    ASSERT_EQ(floatToHalf(f), expected) << std::hex << bits;
  }
}
#endif

TEST(DisplacementSampling, TexelCornersAndEdgesReadTheStoredTexels) {
  const Asset asset = displacedAsset(3, 8, 64, DisplacementMode::Vector);
  const AssetTextureArray& a = asset.displacement->displacement;
  for (uint32_t f = 0; f < asset.base.quads.size(); ++f) {
    const DisplacementTile& tile = asset.displacement->tiles[f];
    for (uint32_t m = 0; m < tile.levels; ++m) {
      const uint32_t r = tile.size >> m;
      uint32_t x0 = 0, y0 = 0;
      ds::cubistTileOrigin(tile, m, x0, y0);
      for (uint32_t j = 0; j <= r; ++j)
        for (uint32_t i = 0; i <= r; ++i) {
          const glm::vec3 d = sampleDisplacement(asset, f, float(i) / float(r), float(j) / float(r), m);
          const std::size_t at = a.texelIndex(m, tile.layer, x0 + i, y0 + j);
          for (int c = 0; c < 3; ++c)
            ASSERT_EQ(std::bit_cast<uint32_t>(d[c]), std::bit_cast<uint32_t>(halfToFloat(a.levels[m][at + std::size_t(c)])))
                << "face " << f << " level " << m << " texel " << i << "," << j;
        }
      // Between texels: the bilinear blend of the four around.
      const glm::vec3 mid = sampleDisplacement(asset, f, 0.5f / float(r), 0.5f / float(r), m);
      glm::vec3 expected(0.0f);
      for (uint32_t k = 0; k < 4; ++k) {
        const std::size_t at = a.texelIndex(m, tile.layer, x0 + (k & 1), y0 + (k >> 1));
        for (int c = 0; c < 3; ++c) expected[c] += 0.25f * halfToFloat(a.levels[m][at + std::size_t(c)]);
      }
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(mid[c], expected[c], 1e-6f);
    }
  }
}

TEST(DisplacementSampling, EdgeTapsReadCanonicalPairs) {
  // Face 0 of a grid shares edge 1 with face 1's edge 3; both read the same canonical texels.
  const Asset asset = displacedAsset(3, 8, 64, DisplacementMode::Vector);
  const DisplacementTile &a = asset.displacement->tiles[0], &b = asset.displacement->tiles[1];
  for (uint32_t m = 0; m < a.levels; ++m)
    for (const float s : {0.0f, 0.1f, 0.375f, 0.9f, 1.0f}) {
      const ds::CubistTaps ta = ds::cubistDisplacementEdgeTaps(a, 1, s, m);
      const ds::CubistTaps tb = ds::cubistDisplacementEdgeTaps(b, 3, s, m);
      uint32_t ax = 0, ay = 0, bx = 0, by = 0;
      ds::cubistTileOrigin(a, m, ax, ay);
      ds::cubistTileOrigin(b, m, bx, by);
      EXPECT_EQ(ta.y0 - ay, tb.y0 - by);
      EXPECT_EQ(ta.y1 - ay, tb.y1 - by);
      EXPECT_EQ(ta.x0 - ax, a.size >> m);
      EXPECT_EQ(tb.x0 - bx, 0u);
      EXPECT_EQ(std::bit_cast<uint32_t>(ta.fy), std::bit_cast<uint32_t>(tb.fy));
      EXPECT_EQ(ta.fx, 0.0f);
      EXPECT_EQ(tb.fx, 0.0f);
    }
}

TEST(DisplacementSampling, LevelForTessellation) {
  const DisplacementTile tile{0, 0, 32, 4, 0, 256, 0, 0};
  EXPECT_EQ(ds::cubistDisplacementLevelForTessLevel(tile, 64.0f), 0u);
  EXPECT_EQ(ds::cubistDisplacementLevelForTessLevel(tile, 32.0f), 0u);
  EXPECT_EQ(ds::cubistDisplacementLevelForTessLevel(tile, 16.0f), 1u);
  EXPECT_EQ(ds::cubistDisplacementLevelForTessLevel(tile, 9.0f), 1u);
  EXPECT_EQ(ds::cubistDisplacementLevelForTessLevel(tile, 1.0f), 3u);
  EXPECT_EQ(ds::cubistTileLevelCount(32), 4u);
  EXPECT_EQ(ds::cubistTileLevelCount(4), 1u);
  EXPECT_EQ(ds::cubistTileLevelCount(2), 1u);
}

}  // namespace
}  // namespace cubist
