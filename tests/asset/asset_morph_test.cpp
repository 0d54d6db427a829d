// The morph-target chunks (MTGT, and MWGT for per-texel weights): round trips, and refusal of
// damaged targets or weights, or of either when they do not match the displacement's layout.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <string>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"

namespace cubist {
namespace {

using test::displacedAsset;
using test::expectWellFormedMessage;
using test::patternSet;
using test::refusal;
using test::rewrite;
using test::storeU32;
using test::ChunkDamage;
using test::expectEachDamageRefused;
using test::expectRefusedWith;
using test::withoutChunks;

// displacedAsset with two morph targets on the displacement's tiles.
Asset morphAsset(bool mixed = true) {
  Asset asset = displacedAsset(3, 8, DisplacementMode::Vector, mixed);
  const std::vector<uint32_t>& tiles = asset.displacement->tiles;
  asset.morphTargets.push_back({"bunny-bent", patternSet(tiles, 3, 0.02f), std::nullopt});
  asset.morphTargets.push_back({"bunny-fat", patternSet(tiles, 3, -0.03f), std::nullopt});
  return asset;
}

TEST(AssetMorph, RoundTrip) {
  const Asset asset = morphAsset();
  const Asset decoded = decodeAsset(encodeAsset(asset), "morph.cubist");
  test::expectSameAsset(asset, decoded);
  ASSERT_EQ(decoded.morphTargets.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    const AssetMorphTarget &a = asset.morphTargets[t], &b = decoded.morphTargets[t];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.displacement.channels, b.displacement.channels);
    EXPECT_EQ(a.displacement.words, b.displacement.words);
    EXPECT_EQ(a.displacement.offsets, b.displacement.offsets);
  }
  EXPECT_NE(decoded.morphTargets[0].displacement.words, decoded.morphTargets[1].displacement.words);
}

TEST(AssetMorph, AssetWithoutTargetsHasNoChunk) {
  const std::vector<uint8_t> bytes = encodeAsset(displacedAsset(3, 8, DisplacementMode::Vector));
  for (const Chunk& chunk : parseChunkFile(bytes, "plain.cubist", kAssetFormatVersion))
    EXPECT_NE(chunk.tag.str(), "MTGT");
  EXPECT_TRUE(decodeAsset(bytes, "plain.cubist").morphTargets.empty());
}

TEST(AssetMorph, DamagedOrInconsistentTargetsAreRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(morphAsset());
  // Name bytes: u32 count, then u32 10 + "bunny-bent", u32 9 + "bunny-fat"; then the sets.
  const std::size_t firstSet = 4 + 4 + 10 + 4 + 9;
  const std::size_t firstHeader = firstSet + 8;  // after the u64 length: channels, word count
  const ChunkDamage cases[] = {
      {"MTGT", [](auto& p) { storeU32(p, 0, 0); }, "invalid target count"},
      {"MTGT", [](auto& p) { storeU32(p, 0, 3); }, "chunk 'MTGT'"},
      {"MTGT", [](auto& p) { storeU32(p, 4, 100000); }, "name that is too long"},
      {"MTGT", [](auto& p) { p[8 + 5] = '='; }, "invalid name"},
      {"MTGT", [](auto& p) { p.resize(p.size() - 2); }, "is truncated"},
      {"MTGT", [](auto& p) { p.push_back(0); }, "trailing bytes"},
      {"MTGT", [&](auto& p) { storeU32(p, firstHeader + 4, 2); }, "has the wrong size"},
      {"MTGT", [&](auto& p) { storeU32(p, firstHeader, 1); }, "wrong channel count"},
      {"MTGT", [&](auto& p) { storeU32(p, firstHeader + 8, 3); }, "invalid header"},
      {"MTGT", [&](auto& p) { storeU32(p, firstHeader + 12, 0x7fc00000u); }, "off its quantisation grid"},
      {"DHDR", [](auto& p) { storeU32(p, 0, 1); }, "wrong channel count"},
  };
  expectEachDamageRefused(bytes, cases);
}

TEST(AssetMorph, TargetsAreCheckedAgainstTheDisplacement) {
  const auto refused = [](const Asset& asset, const std::function<bool(const ChunkTag&, std::vector<uint8_t>&)>& edit) {
    return refusal(rewrite(encodeAsset(asset), edit));
  };
  {  // Without the displacement chunks the targets have no tiles.
    const std::string message = refused(morphAsset(), [](const ChunkTag& tag, std::vector<uint8_t>&) {
      const std::string t = tag.str();
      return t != "DHDR" && t != "DTIL" && t != "DMAP";
    });
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("need vector displacement"), std::string::npos) << message;
  }
  {  // Along-the-normal displacement (its arrays swapped in from a normal-mode asset).
    const std::vector<uint8_t> normal = encodeAsset(displacedAsset(3, 8, DisplacementMode::Normal));
    std::vector<std::vector<uint8_t>> normalChunks;
    for (const Chunk& chunk : parseChunkFile(normal, "n.cubist", kAssetFormatVersion))
      if (chunk.tag.str() == "DHDR" || chunk.tag.str() == "DMAP")
        normalChunks.emplace_back(chunk.payload.begin(), chunk.payload.end());
    const std::string message = refused(morphAsset(), [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
      if (tag.str() == "DHDR") p = normalChunks[0];
      if (tag.str() == "DMAP") p = normalChunks[1];
      return true;
    });
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("need vector displacement"), std::string::npos) << message;
  }
  {  // Targets on other tiles: every face at 8 against the mixed sizes of morphAsset's.
    // encodeAsset refuses inconsistent assets, so the MTGT comes from a consistent asset
    // of other tile sizes, and is put into morphAsset's file.
    const std::vector<uint8_t> otherBytes = encodeAsset(morphAsset(false));  // the payloads point into it
    std::vector<uint8_t> mtgt;
    for (const Chunk& chunk : parseChunkFile(otherBytes, "b.cubist", kAssetFormatVersion))
      if (chunk.tag.str() == "MTGT") mtgt.assign(chunk.payload.begin(), chunk.payload.end());
    ASSERT_FALSE(mtgt.empty());
    const std::string message = refused(morphAsset(), [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
      if (tag.str() == "MTGT") p = mtgt;
      return true;
    });
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("morph target 'bunny-bent'"), std::string::npos) << message;
    EXPECT_NE(message.find("invalid header"), std::string::npos) << message;  // a run read at the wrong size
  }
  {  // The same name twice.
    const std::string message = refused(morphAsset(), [](const ChunkTag& tag, std::vector<uint8_t>& p) {
      if (tag.str() == "MTGT") {
        storeU32(p, 4 + 4 + 10, 10);  // "bunny-fat" -> "bunny-bent": one byte longer
        const std::string name = "bunny-bent";
        p.erase(p.begin() + 4 + 4 + 10 + 4, p.begin() + 4 + 4 + 10 + 4 + 9);
        p.insert(p.begin() + 4 + 4 + 10 + 4, name.begin(), name.end());
      }
      return true;
    });
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("appears twice"), std::string::npos) << message;
  }
}

// Weights in [0, 1] on the grid 2^-7: 8-bit values 0..128 from 0, a pattern.
AssetTileSet weightSet(const std::vector<uint32_t>& tiles) {
  namespace ds = displacement_sampling;
  AssetTileSet set;
  set.channels = 1;
  for (std::size_t f = 0; f < tiles.size(); ++f) {
    const ds::CubistTile tile = ds::cubistUnpackTile(tiles[f]);
    set.offsets.push_back(uint32_t(set.words.size()));
    set.words.push_back(ds::cubistTileHeader(1, -7));
    set.words.push_back(0u);  // bias 0.0f
    const std::size_t first = set.words.size();
    const uint32_t words = ds::cubistTileWords(tile.size, 1, 8) - 2;
    set.words.resize(first + words, 0u);
    for (std::size_t k = 0; k < std::size_t(words) * 4; ++k)
      set.words[first + k / 4] |= uint32_t(64.0 + 64.0 * std::sin(0.37 * double(k))) << (8 * (k % 4));
  }
  return set;
}

// morphAsset with per-texel weights on its second target only.
Asset weightedAsset() {
  Asset asset = morphAsset();
  asset.morphTargets[1].weights = weightSet(asset.displacement->tiles);
  return asset;
}

TEST(AssetMorphWeights, RoundTrip) {
  const Asset asset = weightedAsset();
  const Asset decoded = decodeAsset(encodeAsset(asset), "morph.cubist");
  ASSERT_EQ(decoded.morphTargets.size(), 2u);
  EXPECT_FALSE(decoded.morphTargets[0].weights.has_value());
  ASSERT_TRUE(decoded.morphTargets[1].weights.has_value());
  EXPECT_EQ(decoded.morphTargets[1].weights->channels, 1u);
  EXPECT_EQ(decoded.morphTargets[1].weights->words, asset.morphTargets[1].weights->words);
  // Without weights the chunk is not written at all.
  for (const Chunk& chunk : parseChunkFile(encodeAsset(morphAsset()), "m.cubist", kAssetFormatVersion))
    EXPECT_NE(chunk.tag.str(), "MWGT");
}

TEST(AssetMorphWeights, DamagedOrInconsistentWeightsAreRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(weightedAsset());
  // MWGT: u32 count; target 0: u64 0; target 1: u64 length, then the set's channels and word
  // count, then face 0's run: its header, its bias and its values.
  const std::size_t secondHeader = 4 + 8 + 8;
  const std::size_t firstRun = secondHeader + 8;
  const ChunkDamage cases[] = {
      {"MWGT", [](auto& p) { storeU32(p, 0, 3); }, "wrong target count"},
      {"MWGT", [](auto& p) { p.resize(p.size() - 2); }, "is truncated"},
      {"MWGT", [](auto& p) { p.resize(6); }, "is truncated"},
      {"MWGT", [](auto& p) { p.push_back(0); }, "trailing bytes"},
      {"MWGT", [&](auto& p) { p[firstRun + 8] = 0xff; }, "outside [0, 1]"},  // 255 / 128
      {"MWGT", [&](auto& p) { storeU32(p, firstRun + 4, std::bit_cast<uint32_t>(-0.5f)); }, "outside [0, 1]"},
      {"MWGT", [&](auto& p) { storeU32(p, firstRun + 4, 0x7f800000u); }, "off its quantisation grid"},
      {"MWGT", [&](auto& p) { storeU32(p, secondHeader, 3); }, "wrong channel count"},
  };
  expectEachDamageRefused(bytes, cases);
  // Without the targets, the weights belong to nothing.
  expectRefusedWith(withoutChunks(bytes, {"MTGT"}), "without it");
}

TEST(AssetMorphWeights, WeightsOfAnotherLayoutAreRefused) {
  // The MWGT of a consistent asset with other tile sizes, put into weightedAsset's file.
  Asset other = morphAsset(false);
  other.morphTargets[1].weights = weightSet(other.displacement->tiles);
  const std::vector<uint8_t> otherBytes = encodeAsset(other);
  std::vector<uint8_t> mwgt;
  for (const Chunk& chunk : parseChunkFile(otherBytes, "b.cubist", kAssetFormatVersion))
    if (chunk.tag.str() == "MWGT") mwgt.assign(chunk.payload.begin(), chunk.payload.end());
  ASSERT_FALSE(mwgt.empty());
  const std::string message = refusal(rewrite(encodeAsset(weightedAsset()), [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
    if (tag.str() == "MWGT") p = mwgt;
    return true;
  }));
  expectWellFormedMessage(message);
  EXPECT_NE(message.find("'bunny-fat' weights"), std::string::npos) << message;
}

}  // namespace
}  // namespace cubist
