// The heat maps' chunk HEAT: round trip, old assets without it, and refusal of damaged or
// inconsistent heat maps (asset.h, docs/asset-format.md).
#include <gtest/gtest.h>

#include <bit>
#include <functional>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"
#include "cubist/engine/displacement_sampling.h"

namespace cubist {
namespace {

using test::displacedAsset;
using test::expectWellFormedMessage;
using test::refusal;
using test::rewrite;
using test::storeU32;
using test::ChunkDamage;
using test::expectEachDamageRefused;
using test::expectRefusedWith;
using test::withoutChunks;

// A 1-channel set over `tiles`, 8-bit values on the grid 2^exponent from `low` up: every
// decoded value in [low, low + 255 * 2^exponent].
AssetTileSet heatSet(const std::vector<uint32_t>& tiles, float low, int exponent) {
  namespace ds = displacement_sampling;
  AssetTileSet set;
  set.channels = 1;
  for (std::size_t f = 0; f < tiles.size(); ++f) {
    const ds::CubistTile tile = ds::cubistUnpackTile(tiles[f]);
    set.offsets.push_back(uint32_t(set.words.size()));
    set.words.push_back(ds::cubistTileHeader(1u, exponent));
    set.words.push_back(std::bit_cast<uint32_t>(low));
    const std::size_t first = set.words.size();
    const uint32_t words = ds::cubistTileWords(tile.size, 1, 8) - 2;
    set.words.resize(first + words, 0u);
    for (std::size_t k = 0; k < std::size_t(words) * 4; ++k)
      set.words[first + k / 4] |= uint32_t((k * 7 + f) % 64) << (8 * (k % 4));
  }
  return set;
}

Asset heatAsset(bool mixed = true) {
  Asset asset = displacedAsset(4, 8, DisplacementMode::Vector, mixed);
  const std::vector<uint32_t>& tiles = asset.displacement->tiles;
  asset.heatMaps = AssetHeatMaps{{heatSet(tiles, 1.0f, -6), heatSet(tiles, -1.0f, -5), heatSet(tiles, 0.0f, -14)}};
  return asset;
}

bool hasChunk(const std::vector<uint8_t>& bytes, const char* tag) {
  for (const Chunk& chunk : parseChunkFile(bytes, "h.cubist", kAssetFormatVersion))
    if (chunk.tag.str() == tag) return true;
  return false;
}

TEST(AssetHeat, RoundTrip) {
  const Asset asset = heatAsset();
  const std::vector<uint8_t> bytes = encodeAsset(asset);
  ASSERT_TRUE(hasChunk(bytes, "HEAT"));
  const Asset decoded = decodeAsset(bytes, "heat.cubist");
  ASSERT_TRUE(decoded.heatMaps.has_value());
  for (std::size_t m = 0; m < kHeatMeasures; ++m) {
    EXPECT_EQ(decoded.heatMaps->sets[m].channels, 1u);
    EXPECT_EQ(decoded.heatMaps->sets[m].words, asset.heatMaps->sets[m].words) << heatMeasureName(HeatMeasure(m));
    EXPECT_EQ(decoded.heatMaps->sets[m].offsets, asset.heatMaps->sets[m].offsets);
  }
  // The decoded values are the ones written: face 2's texel (1, 0) of the distance set.
  const auto tile = decoded.displacement->tile(2);
  EXPECT_EQ(tileValue(decoded.heatMaps->set(HeatMeasure::Distance), tile, 2, 0, 1, 0, 0),
            std::ldexp(float((1 * 7 + 2) % 64), -14));
  // Without heat maps the chunk is not written.
  EXPECT_FALSE(hasChunk(encodeAsset(displacedAsset(4, 8, DisplacementMode::Vector)), "HEAT"));
}

TEST(AssetHeat, AnAssetBakedBeforeHeatMapsStillLoads) {
  // The same file without its HEAT chunk, as a bake before heat maps wrote it.
  const std::vector<uint8_t> old =
      rewrite(encodeAsset(heatAsset()), [](const ChunkTag& tag, std::vector<uint8_t>&) { return tag.str() != "HEAT"; });
  const Asset decoded = decodeAsset(old, "old.cubist");
  EXPECT_FALSE(decoded.heatMaps.has_value());
  EXPECT_TRUE(decoded.displacement.has_value());
}

TEST(AssetHeat, DamagedOrInconsistentHeatMapsAreRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(heatAsset());
  // HEAT: u32 count; the angle set: u64 length, u32 channels, u32 word count, then face 0's
  // run: its header, its bias and its values.
  const std::size_t angleSet = 4 + 8;
  const std::size_t firstRun = angleSet + 8;
  const ChunkDamage cases[] = {
      {"HEAT", [](auto& p) { storeU32(p, 0, 2); }, "wrong measure count"},
      {"HEAT", [](auto& p) { p.resize(2); }, "is truncated"},
      {"HEAT", [](auto& p) { p.resize(p.size() - 3); }, "is truncated"},
      {"HEAT", [](auto& p) { p.push_back(0); }, "trailing bytes"},
      {"HEAT", [](auto& p) { std::fill(p.begin() + 4, p.begin() + 12, 0); }, "empty tile set"},
      {"HEAT", [&](auto& p) { storeU32(p, angleSet, 3); }, "wrong channel count"},
      // An angle distortion below 1, a value past 16.
      {"HEAT", [&](auto& p) { storeU32(p, firstRun + 4, std::bit_cast<uint32_t>(0.5f)); }, "outside [1, 16]"},
      {"HEAT", [&](auto& p) { storeU32(p, firstRun + 4, std::bit_cast<uint32_t>(15.5f)); }, "outside [1, 16]"},
      {"HEAT", [&](auto& p) { storeU32(p, firstRun + 4, 0x7f800000u); }, "off its quantisation grid"},
  };
  expectEachDamageRefused(bytes, cases);
  // Without displacement the heat maps have no tiles to lie on.
  expectRefusedWith(withoutChunks(bytes, {"DHDR", "DTIL", "DMAP"}), "heat maps need displacement");
}

TEST(AssetHeat, HeatMapsOfAnotherLayoutAreRefused) {
  // The HEAT of a consistent asset with other tile sizes, put into heatAsset's file.
  std::vector<uint8_t> other;
  const std::vector<uint8_t> otherBytes = encodeAsset(heatAsset(false));
  for (const Chunk& chunk : parseChunkFile(otherBytes, "b.cubist", kAssetFormatVersion))
    if (chunk.tag.str() == "HEAT") other.assign(chunk.payload.begin(), chunk.payload.end());
  ASSERT_FALSE(other.empty());
  const std::string message = refusal(rewrite(encodeAsset(heatAsset()), [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
    if (tag.str() == "HEAT") p = other;
    return true;
  }));
  expectWellFormedMessage(message);
  EXPECT_NE(message.find("angle heat map"), std::string::npos) << message;
}

}  // namespace
}  // namespace cubist
