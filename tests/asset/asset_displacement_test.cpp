// The displacement chunks (DHDR, DTIL, DMAP): round trips, refusal of damaged or inconsistent
// ones and of older formats, the engine's half-float conversion, decoding and CPU sampling.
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
using test::ChunkDamage;
using test::expectEachDamageRefused;
using test::expectRefusedWith;
using test::withoutChunks;

using test::displacedAsset;

void expectSameDisplacement(const Asset& a, const Asset& b) {
  ASSERT_EQ(a.displacement.has_value(), b.displacement.has_value());
  if (!a.displacement) return;
  const AssetDisplacement &x = *a.displacement, &y = *b.displacement;
  EXPECT_EQ(x.mode, y.mode);
  EXPECT_EQ(x.tiles, y.tiles);
  EXPECT_EQ(x.displacement.channels, y.displacement.channels);
  EXPECT_EQ(x.displacement.words, y.displacement.words);
  EXPECT_EQ(x.displacement.offsets, y.displacement.offsets);
}

TEST(AssetDisplacement, RoundTripVectorAndNormal) {
  for (const DisplacementMode mode : {DisplacementMode::Vector, DisplacementMode::Normal}) {
    const Asset asset = displacedAsset(3, 8, mode);
    const Asset decoded = decodeAsset(encodeAsset(asset), "disp.cubist");
    test::expectSameAsset(asset, decoded);
    expectSameDisplacement(asset, decoded);
  }
}

TEST(AssetDisplacement, EveryTileSizeAndWidth) {
  for (const uint32_t r : {8u, 16u, 32u, 64u}) {
    const Asset asset = displacedAsset(4, r, DisplacementMode::Vector);
    expectSameDisplacement(asset, decodeAsset(encodeAsset(asset), "sizes.cubist"));
  }
}

TEST(AssetDisplacement, AssetWithoutDisplacementHasNoDisplacementChunks) {
  const std::vector<uint8_t> bytes = encodeAsset(gridAsset(2));
  for (const Chunk& chunk : parseChunkFile(bytes, "x", kAssetFormatVersion))
    EXPECT_NE(chunk.tag.str()[0], 'D') << chunk.tag.str();
  EXPECT_FALSE(decodeAsset(bytes, "x").displacement.has_value());
}

TEST(AssetDisplacement, MissingChunkOfTheGroupIsRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(displacedAsset(3, 8, DisplacementMode::Vector));
  for (const ChunkTag dropped : {chunkTag("DHDR"), chunkTag("DTIL"), chunkTag("DMAP")}) {
    const std::string message =
        refusal(rewrite(bytes, [&](const ChunkTag& tag, std::vector<uint8_t>&) { return !(tag == dropped); }));
    expectWellFormedMessage(message);
    std::string expected = dropped.str();
    expected.append("' is missing");
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

TEST(AssetDisplacement, InconsistentChunksAreRefused) {
  const Asset asset = displacedAsset(3, 8, DisplacementMode::Vector);
  const std::vector<uint8_t> bytes = encodeAsset(asset);
  const uint32_t tile1 = asset.displacement->tiles[1];
  const uint32_t run1 = 2 + asset.displacement->displacement.offsets[1];  // words into DMAP's payload
  const ChunkDamage cases[] = {
      {"DHDR", [](auto& p) { storeU32(p, 0, 7); }, "mode is unknown"},
      {"DHDR", [](auto& p) { storeU32(p, 4, 3); }, "reserved field"},
      {"DHDR", [](auto& p) { storeU32(p, 0, 1); }, "wrong channel count"},
      {"DTIL", [](auto& p) { p.resize(p.size() - 4); }, "tiles do not match the quads"},
      {"DTIL", [&](auto& p) { storeU32(p, 4, tile1 ^ (15u << 3)); }, "wrong edge flags"},
      {"DTIL", [&](auto& p) { storeU32(p, 4, (tile1 & ~7u) | 7u); }, "is invalid"},
      {"DTIL", [&](auto& p) { storeU32(p, 4, tile1 | (1u << 24)); }, "is invalid"},
      {"DTIL", [&](auto& p) { storeU32(p, 4, tile1 + (1u << 8)); }, "wrong size on edge 0"},
      {"DTIL", [&](auto& p) { storeU32(p, 4, (tile1 & ~7u) | 4u); }, "wrong size on edge"},
      {"DMAP", [](auto& p) { p.resize(p.size() - 4); }, "has the wrong size"},
      {"DMAP", [](auto& p) { p.resize(p.size() - 1); }, "not a whole number"},
      {"DMAP", [](auto& p) { storeU32(p, 0, 2); }, "invalid channel count"},
      {"DMAP", [](auto& p) { p.resize(4); }, "no tile-set header"},
      {"DMAP", [&](auto& p) { storeU32(p, 4 * run1, 3u); }, "invalid header"},
      {"DMAP", [&](auto& p) { storeU32(p, 4 * run1, displacement_sampling::cubistTileHeader(1, 60)); },
       "invalid quantisation step"},
      {"DMAP", [&](auto& p) { storeU32(p, 4 * (run1 + 1), std::bit_cast<uint32_t>(0.3f)); }, "off its quantisation grid"},
      {"DMAP", [&](auto& p) { storeU32(p, 4 * (run1 + 1), 0x7f800000u); }, "off its quantisation grid"},
      {"DMAP", [&](auto& p) { storeU32(p, 4, (uint32_t(p.size()) / 4 - 2) + 5), p.resize(p.size() + 20, 0); },
       "trailing words"},
  };
  expectEachDamageRefused(bytes, cases);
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

// The stored value of (face, level, i, j), decoded here by hand from the run's words.
glm::vec3 storedTexel(const Asset& asset, uint32_t f, uint32_t m, uint32_t i, uint32_t j) {
  const AssetTileSet& set = asset.displacement->displacement;
  const ds::CubistTile tile = asset.displacement->tile(f);
  const uint32_t at = set.offsets[f], header = set.words[at];
  const uint32_t bits = 4u << (header & 3u);
  const int exponent = int((header >> 8) & 255u) - 128;
  const uint32_t r = tile.size >> m;
  std::size_t value = 0;
  for (uint32_t l = 0; l < m; ++l) value += std::size_t((tile.size >> l) + 1) * ((tile.size >> l) + 1) * set.channels;
  value += (std::size_t(j) * (r + 1) + i) * set.channels;
  glm::vec3 out(0.0f);
  for (uint32_t c = 0; c < set.channels; ++c, ++value) {
    const uint32_t word = set.words[at + 1 + set.channels + value * bits / 32];
    const uint32_t q = (word >> (value * bits % 32)) & ((1u << bits) - 1u);
    out[int(c)] = float(double(std::bit_cast<float>(set.words[at + 1 + c])) + std::ldexp(double(q), exponent));
  }
  return out;
}

TEST(DisplacementSampling, TexelCornersAndEdgesReadTheStoredTexels) {
  const Asset asset = decodeAsset(encodeAsset(displacedAsset(3, 16, DisplacementMode::Vector)), "x");
  for (uint32_t f = 0; f < asset.base.quads.size(); ++f) {
    const ds::CubistTile tile = asset.displacement->tile(f);
    for (uint32_t m = 0; m < tile.levels; ++m) {
      const uint32_t r = tile.size >> m;
      const float density = float(r);
      for (uint32_t j = 1; j < r; ++j)  // inside: the face's own level for the density
        for (uint32_t i = 1; i < r; ++i) {
          const glm::vec3 d = sampleDisplacement(asset, f, float(i) / float(r), float(j) / float(r), density);
          const glm::vec3 e = storedTexel(asset, f, m, i, j);
          for (int c = 0; c < 3; ++c)
            ASSERT_EQ(std::bit_cast<uint32_t>(d[c]), std::bit_cast<uint32_t>(e[c]))
                << "face " << f << " level " << m << " texel " << i << "," << j;
        }
      // Between texels: the bilinear blend of the four around.
      const glm::vec3 mid = sampleDisplacement(asset, f, 1.5f / float(r), 1.5f / float(r), density);
      const glm::vec3 expected = 0.25f * (storedTexel(asset, f, m, 1, 1) + storedTexel(asset, f, m, 2, 1) +
                                          storedTexel(asset, f, m, 1, 2) + storedTexel(asset, f, m, 2, 2));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(mid[c], expected[c], 1e-6f);
    }
  }
}

TEST(DisplacementSampling, EdgeTapsOfMixedSizesReadTheEdgesResolution) {
  // Faces 0 (16) and 1 (8) of a grid share face 0's edge 1 and face 1's edge 3, at resolution 8.
  const Asset asset = displacedAsset(3, 16, DisplacementMode::Vector);
  const ds::CubistTile a = asset.displacement->tile(0), b = asset.displacement->tile(1);
  ASSERT_EQ(a.size, 16u);
  ASSERT_EQ(b.size, 8u);
  ASSERT_EQ(ds::cubistTileEdgeSize(a, 1), 8u);
  ASSERT_EQ(ds::cubistTileEdgeSize(b, 3), 8u);
  for (const float density : {64.0f, 8.0f, 5.0f, 4.0f, 1.0f})
    for (const float s : {0.0f, 0.1f, 0.375f, 0.9f, 1.0f}) {
      const ds::CubistTaps ta = ds::cubistDisplacementEdgeTaps(a, 1, s, density);
      const ds::CubistTaps tb = ds::cubistDisplacementEdgeTaps(b, 3, s, density);
      EXPECT_EQ(ta.r, tb.r);
      EXPECT_EQ(ta.level, tb.level + 1);  // the finer face reads one level down
      EXPECT_EQ(ta.j0, tb.j0);
      EXPECT_EQ(ta.j1, tb.j1);
      EXPECT_EQ(ta.i0, ta.r);
      EXPECT_EQ(tb.i0, 0u);
      EXPECT_EQ(std::bit_cast<uint32_t>(ta.fy), std::bit_cast<uint32_t>(tb.fy));
      EXPECT_EQ(ta.fx, 0.0f);
      EXPECT_EQ(tb.fx, 0.0f);
    }
}

TEST(DisplacementSampling, LevelForDensity) {
  EXPECT_EQ(ds::cubistLevelForDensity(32, 64.0f), 0u);
  EXPECT_EQ(ds::cubistLevelForDensity(32, 32.0f), 0u);
  EXPECT_EQ(ds::cubistLevelForDensity(32, 16.0f), 1u);
  EXPECT_EQ(ds::cubistLevelForDensity(32, 9.0f), 1u);
  EXPECT_EQ(ds::cubistLevelForDensity(32, 1.0f), 3u);
  EXPECT_EQ(ds::cubistTileLevelCount(32), 4u);
  EXPECT_EQ(ds::cubistTileLevelCount(4), 1u);
  EXPECT_EQ(ds::cubistTileLevelCount(64), 5u);
}

TEST(DisplacementSampling, TileWordsRoundTrip) {
  for (const uint32_t size : {4u, 8u, 16u, 32u, 64u}) {
    const uint32_t word = ds::cubistPackTile(size, 0b1010u, 4u, std::min(size, 8u), size, std::min(size, 16u));
    const ds::CubistTile t = ds::cubistUnpackTile(word);
    EXPECT_EQ(t.size, size);
    EXPECT_EQ(t.levels, ds::cubistTileLevelCount(size));
    EXPECT_EQ(t.edgeFlags, 0b1010u);
    EXPECT_EQ(ds::cubistTileEdgeSize(t, 0), 4u);
    EXPECT_EQ(ds::cubistTileEdgeSize(t, 1), std::min(size, 8u));
    EXPECT_EQ(ds::cubistTileEdgeSize(t, 2), size);
    EXPECT_EQ(ds::cubistTileEdgeSize(t, 3), std::min(size, 16u));
  }
}

TEST(DisplacementSampling, DecodingIsExact) {
  // bias + 2^e q is k 2^e exactly for every width and a bias on the grid.
  for (const int e : {-20, -12, -7, 0})
    for (const int64_t k0 : {int64_t(-4000000), int64_t(-3), int64_t(0), int64_t(77), int64_t(4000000)})
      for (const uint32_t q : {0u, 1u, 15u, 255u, 65535u}) {
        const float bias = float(std::ldexp(double(k0), e));
        const float v = ds::cubistDecodeTexel(bias, e, q);
        EXPECT_EQ(double(v), std::ldexp(double(k0 + int64_t(q)), e));
      }
}

}  // namespace
}  // namespace cubist
