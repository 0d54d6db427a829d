// The morph-target chunks (MTGT, and MWGT for per-texel weights): round trips, and refusal of
// damaged targets or weights, or of either when they do not match the displacement's layout.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "asset_test_util.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"

namespace cubist {
namespace {

using test::displacedAsset;
using test::expectWellFormedMessage;
using test::patternArray;
using test::refusal;
using test::rewrite;
using test::storeU32;

// displacedAsset with two morph targets in the displacement's layout.
Asset morphAsset() {
  Asset asset = displacedAsset(3, 4, 32, DisplacementMode::Vector);
  const AssetTextureArray& d = asset.displacement->displacement;
  asset.morphTargets.push_back({"bunny-bent", patternArray(d.layerSize, d.layers, 3, 0.02f), std::nullopt});
  asset.morphTargets.push_back({"bunny-fat", patternArray(d.layerSize, d.layers, 3, -0.03f), std::nullopt});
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
    EXPECT_EQ(a.displacement.layerSize, b.displacement.layerSize);
    EXPECT_EQ(a.displacement.layers, b.displacement.layers);
    EXPECT_EQ(a.displacement.channels, b.displacement.channels);
    EXPECT_EQ(a.displacement.levels, b.displacement.levels);
  }
  EXPECT_NE(decoded.morphTargets[0].displacement.levels, decoded.morphTargets[1].displacement.levels);
}

TEST(AssetMorph, AssetWithoutTargetsHasNoChunk) {
  const std::vector<uint8_t> bytes = encodeAsset(displacedAsset(3, 4, 32, DisplacementMode::Vector));
  for (const Chunk& chunk : parseChunkFile(bytes, "plain.cubist", kAssetFormatVersion))
    EXPECT_NE(chunk.tag.str(), "MTGT");
  EXPECT_TRUE(decodeAsset(bytes, "plain.cubist").morphTargets.empty());
}

TEST(AssetMorph, DamagedOrInconsistentTargetsAreRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(morphAsset());
  // Name bytes: u32 count, then u32 10 + "bunny-bent", u32 9 + "bunny-fat"; then the arrays.
  const std::size_t firstArray = 4 + 4 + 10 + 4 + 9;
  const std::size_t firstHeader = firstArray + 8;  // after the u64 length
  struct Case {
    const char* tag;
    std::function<bool(std::vector<uint8_t>&)> edit;
    const char* expected;
  };
  const Case cases[] = {
      {"MTGT", [](auto& p) { storeU32(p, 0, 0); return true; }, "invalid target count"},
      {"MTGT", [](auto& p) { storeU32(p, 0, 3); return true; }, "chunk 'MTGT'"},
      {"MTGT", [](auto& p) { storeU32(p, 4, 100000); return true; }, "name that is too long"},
      {"MTGT", [](auto& p) { p[8 + 5] = '='; return true; }, "invalid name"},
      {"MTGT", [](auto& p) { p.resize(p.size() - 2); return true; }, "is truncated"},
      {"MTGT", [](auto& p) { p.push_back(0); return true; }, "trailing bytes"},
      {"MTGT", [&](auto& p) { storeU32(p, firstHeader + 4, 2); return true; }, "has the wrong size"},
      {"MTGT", [&](auto& p) { storeU32(p, firstHeader + 8, 1); return true; }, "has the wrong size"},
      {"MTGT", [&](auto& p) { p[firstHeader + 16] = 0x00; p[firstHeader + 17] = 0x7c; return true; },
       "not finite"},
      {"DHDR", [](auto& p) { storeU32(p, 0, 1); return true; }, "wrong channel count"},
  };
  for (const Case& c : cases) {
    const std::string message = refusal(rewrite(bytes, [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
      return tag.str() == c.tag ? c.edit(p) : true;
    }));
    expectWellFormedMessage(message);
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.tag << ": " << message;
  }
}

TEST(AssetMorph, TargetsAreCheckedAgainstTheDisplacement) {
  const auto refused = [](const Asset& asset, const std::function<bool(const ChunkTag&, std::vector<uint8_t>&)>& edit) {
    return refusal(rewrite(encodeAsset(asset), edit));
  };
  {  // Without the displacement chunks the targets have no tiles.
    const std::string message = refused(morphAsset(), [](const ChunkTag& tag, std::vector<uint8_t>&) {
      const std::string t = tag.str();
      return t != "DHDR" && t != "DTIL" && t != "DMAP" && t != "NMAP";
    });
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("need vector displacement"), std::string::npos) << message;
  }
  {  // Along-the-normal displacement (its arrays swapped in from a normal-mode asset).
    const std::vector<uint8_t> normal = encodeAsset(displacedAsset(3, 4, 32, DisplacementMode::Normal));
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
  {  // A target of another layout: a layer more than the displacement.
    // encodeAsset refuses inconsistent assets, so the MTGT comes from a consistent asset
    // whose arrays have one layer more, and is put into morphAsset's file.
    Asset bigger = morphAsset();
    const AssetTextureArray d = bigger.displacement->displacement;
    bigger.displacement->displacement = patternArray(d.layerSize, d.layers + 1, 3, 0.01f);
    bigger.displacement->normals = patternArray(d.layerSize, d.layers + 1, 3, 1.0f);
    for (AssetMorphTarget& t : bigger.morphTargets)
      t.displacement = patternArray(d.layerSize, d.layers + 1, 3, 0.02f);
    std::vector<uint8_t> mtgt;
    const std::vector<uint8_t> biggerBytes = encodeAsset(bigger);  // the chunks' payloads point into it
    for (const Chunk& chunk : parseChunkFile(biggerBytes, "b.cubist", kAssetFormatVersion))
      if (chunk.tag.str() == "MTGT") mtgt.assign(chunk.payload.begin(), chunk.payload.end());
    ASSERT_FALSE(mtgt.empty());
    const std::string message = refused(morphAsset(), [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
      if (tag.str() == "MTGT") p = mtgt;
      return true;
    });
    expectWellFormedMessage(message);
    EXPECT_NE(message.find("does not match the displacement layout"), std::string::npos) << message;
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

// Weights in [0, 1]: 0.5 + 0.5 sin, as halves.
AssetTextureArray weightArray(uint32_t layerSize, uint32_t layers) {
  AssetTextureArray a = patternArray(layerSize, layers, 1, 1.0f);
  for (std::vector<uint16_t>& level : a.levels)
    for (uint16_t& h : level) h = floatToHalf(0.5f + 0.5f * halfToFloat(h));
  return a;
}

// morphAsset with per-texel weights on its second target only.
Asset weightedAsset() {
  Asset asset = morphAsset();
  const AssetTextureArray& d = asset.displacement->displacement;
  asset.morphTargets[1].weights = weightArray(d.layerSize, d.layers);
  return asset;
}

TEST(AssetMorphWeights, RoundTrip) {
  const Asset asset = weightedAsset();
  const Asset decoded = decodeAsset(encodeAsset(asset), "morph.cubist");
  ASSERT_EQ(decoded.morphTargets.size(), 2u);
  EXPECT_FALSE(decoded.morphTargets[0].weights.has_value());
  ASSERT_TRUE(decoded.morphTargets[1].weights.has_value());
  EXPECT_EQ(decoded.morphTargets[1].weights->channels, 1u);
  EXPECT_EQ(decoded.morphTargets[1].weights->levels, asset.morphTargets[1].weights->levels);
  // Without weights the chunk is not written at all.
  for (const Chunk& chunk : parseChunkFile(encodeAsset(morphAsset()), "m.cubist", kAssetFormatVersion))
    EXPECT_NE(chunk.tag.str(), "MWGT");
}

TEST(AssetMorphWeights, DamagedOrInconsistentWeightsAreRefused) {
  const std::vector<uint8_t> bytes = encodeAsset(weightedAsset());
  // MWGT: u32 count; target 0: u64 0; target 1: u64 length, then the array's 16-byte header
  // (layer size, layers, channels, levels) and its halves.
  const std::size_t secondHeader = 4 + 8 + 8;
  const std::size_t firstHalf = secondHeader + 16;
  struct Case {
    std::function<bool(const ChunkTag&, std::vector<uint8_t>&)> edit;
    const char* expected;
  };
  const auto mwgt = [](std::function<void(std::vector<uint8_t>&)> f) {
    return [f](const ChunkTag& tag, std::vector<uint8_t>& p) {
      if (tag.str() == "MWGT") f(p);
      return true;
    };
  };
  const Case cases[] = {
      {mwgt([](auto& p) { storeU32(p, 0, 3); }), "wrong target count"},
      {mwgt([](auto& p) { p.resize(p.size() - 2); }), "is truncated"},
      {mwgt([](auto& p) { p.resize(6); }), "is truncated"},
      {mwgt([](auto& p) { p.push_back(0); }), "trailing bytes"},
      {mwgt([&](auto& p) { p[firstHalf] = 0x01; p[firstHalf + 1] = 0x3c; }), "outside [0, 1]"},  // 1.0009765625
      {mwgt([&](auto& p) { p[firstHalf] = 0x00; p[firstHalf + 1] = 0xb8; }), "outside [0, 1]"},  // -0.5
      {mwgt([&](auto& p) { p[firstHalf] = 0x00; p[firstHalf + 1] = 0x7e; }), "not finite"},
      {mwgt([&](auto& p) { storeU32(p, secondHeader + 8, 3); }), "has the wrong size"},
      // Without the targets, the weights belong to nothing.
      {[](const ChunkTag& tag, std::vector<uint8_t>&) { return tag.str() != "MTGT"; }, "without it"},
  };
  for (const Case& c : cases) {
    const std::string message = refusal(rewrite(bytes, c.edit));
    expectWellFormedMessage(message);
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.expected << ": " << message;
  }
}

TEST(AssetMorphWeights, WeightsOfAnotherLayoutAreRefused) {
  // The MWGT of a consistent asset whose arrays have one layer more, put into weightedAsset's file.
  Asset bigger = weightedAsset();
  const AssetTextureArray d = bigger.displacement->displacement;
  bigger.displacement->displacement = patternArray(d.layerSize, d.layers + 1, 3, 0.01f);
  bigger.displacement->normals = patternArray(d.layerSize, d.layers + 1, 3, 1.0f);
  for (AssetMorphTarget& t : bigger.morphTargets) t.displacement = patternArray(d.layerSize, d.layers + 1, 3, 0.02f);
  bigger.morphTargets[1].weights = weightArray(d.layerSize, d.layers + 1);
  const std::vector<uint8_t> biggerBytes = encodeAsset(bigger);
  std::vector<uint8_t> mwgt;
  for (const Chunk& chunk : parseChunkFile(biggerBytes, "b.cubist", kAssetFormatVersion))
    if (chunk.tag.str() == "MWGT") mwgt.assign(chunk.payload.begin(), chunk.payload.end());
  ASSERT_FALSE(mwgt.empty());
  const std::string message = refusal(rewrite(encodeAsset(weightedAsset()), [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
    if (tag.str() == "MWGT") p = mwgt;
    return true;
  }));
  expectWellFormedMessage(message);
  EXPECT_NE(message.find("do not match the displacement layout"), std::string::npos) << message;
}

}  // namespace
}  // namespace cubist
