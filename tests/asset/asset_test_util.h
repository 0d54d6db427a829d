#pragma once
// Sample assets and comparison helpers shared by the asset tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <map>
#include <vector>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/chunk_file.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist::test {

// A bumpy n x n grid of quads: positions are not round numbers, square ids vary.
inline Asset gridAsset(uint32_t n) {
  Asset asset;
  for (uint32_t y = 0; y <= n; ++y) {
    for (uint32_t x = 0; x <= n; ++x) {
      const float fx = static_cast<float>(x) / 7.0f;
      const float fy = static_cast<float>(y) / 3.0f;
      asset.base.positions.push_back({fx, fy, std::sin(fx * 1.3f) * std::cos(fy) - 0.25f});
    }
  }
  for (uint32_t y = 0; y < n; ++y) {
    for (uint32_t x = 0; x < n; ++x) {
      const uint32_t v = y * (n + 1) + x;
      asset.base.quads.push_back({v, v + 1, v + n + 2, v + n + 1});
      asset.base.quadSquare.push_back((x / 2 + 5 * (y / 3)) % 97);
    }
  }
  asset.metadataJson =
      R"({"inputs":{"mesh":"xxh3:5f1e2a9c"},"settings":{"levels":)" + std::to_string(n % 5) +
      R"(},"metrics":{"hausdorff":0.00125,"name":"grïd \u00e9"}})";
  return asset;
}

// Bitwise equality, so that -0.0f and NaN payloads would count as differences.
inline void expectSameAsset(const Asset& a, const Asset& b) {
  ASSERT_EQ(a.base.positions.size(), b.base.positions.size());
  for (std::size_t i = 0; i < a.base.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(std::bit_cast<uint32_t>(a.base.positions[i][k]),
                std::bit_cast<uint32_t>(b.base.positions[i][k]))
          << "position " << i << " component " << k;
    }
  }
  EXPECT_EQ(a.base.quads, b.base.quads);
  EXPECT_EQ(a.base.quadSquare, b.base.quadSquare);
  EXPECT_EQ(a.metadataJson, b.metadataJson);
}

// The message decodeAsset refuses `bytes` with; fails the test when it accepts them.
inline std::string refusal(std::span<const uint8_t> bytes, const std::string& source = "sample.cubist") {
  try {
    (void)decodeAsset(bytes, source);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "decodeAsset accepted a damaged file of " << bytes.size() << " bytes";
  return {};
}

// Every refusal is one line that names the file and says what to do.
inline void expectWellFormedMessage(const std::string& message,
                                    const std::string& source = "sample.cubist") {
  EXPECT_EQ(message.rfind(source + ": ", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find("re-bake"), std::string::npos) << message;
}

// Writes `value` little-endian at `at`.
inline void storeU32(std::vector<uint8_t>& bytes, std::size_t at, uint32_t value) {
  for (int b = 0; b < 4; ++b) bytes[at + std::size_t(b)] = static_cast<uint8_t>(value >> (8 * b));
}

// Re-lays out `bytes` with `edit` applied to each chunk (return false to drop it).
inline std::vector<uint8_t> rewrite(const std::vector<uint8_t>& bytes,
                                    const std::function<bool(const ChunkTag&, std::vector<uint8_t>&)>& edit) {
  ChunkWriter writer;
  for (const Chunk& chunk : parseChunkFile(bytes, "sample.cubist", kAssetFormatVersion)) {
    std::vector<uint8_t> payload(chunk.payload.begin(), chunk.payload.end());
    if (edit(chunk.tag, payload)) writer.add(chunk.tag, payload);
  }
  return writer.finish(kAssetFormatVersion);
}

// One damage to the chunk tagged `tag`, and words its refusal must contain.
struct ChunkDamage {
  const char* tag;
  std::function<void(std::vector<uint8_t>&)> edit;
  const char* expected;
};
inline std::vector<uint8_t> withoutChunks(const std::vector<uint8_t>& bytes, const std::vector<std::string>& tags) {
  return rewrite(bytes, [&](const ChunkTag& tag, std::vector<uint8_t>&) {
    return std::find(tags.begin(), tags.end(), tag.str()) == tags.end();
  });
}
inline void expectRefusedWith(const std::vector<uint8_t>& damaged, const std::string& expected,
                              const std::string& what = {}) {
  const std::string message = refusal(damaged);
  expectWellFormedMessage(message);
  EXPECT_NE(message.find(expected), std::string::npos) << what << " " << expected << ": " << message;
}
// Each damage alone makes decodeAsset refuse `bytes` with a well-formed message saying it.
inline void expectEachDamageRefused(const std::vector<uint8_t>& bytes, std::span<const ChunkDamage> damages) {
  for (const ChunkDamage& d : damages)
    expectRefusedWith(rewrite(bytes, [&](const ChunkTag& tag, std::vector<uint8_t>& p) {
                        if (tag.str() == d.tag) d.edit(p);
                        return true;
                      }),
                      d.expected, d.tag);
}

// A tile set over `tiles` with `channels` values per texel: runs of every width (face f
// stores 4, 8 or 16 bits by f % 3), a pattern scaled by `scale`, on the grid 2^-12 (the
// reader's checks hold; the shared texels are not made equal).
inline AssetTileSet patternSet(const std::vector<uint32_t>& tiles, uint32_t channels, float scale) {
  namespace ds = displacement_sampling;
  AssetTileSet set;
  set.channels = channels;
  const int exponent = -12;
  for (std::size_t f = 0; f < tiles.size(); ++f) {
    const ds::CubistTile tile = ds::cubistUnpackTile(tiles[f]);
    const uint32_t code = uint32_t(f % 3), bits = 4u << code;
    set.offsets.push_back(uint32_t(set.words.size()));
    set.words.push_back(ds::cubistTileHeader(code, exponent));
    for (uint32_t c = 0; c < channels; ++c)
      set.words.push_back(std::bit_cast<uint32_t>(std::ldexp(std::round(scale * 4096.0f * float(c + 1) - 7.0f), exponent)));
    const std::size_t first = set.words.size();
    const uint32_t words = ds::cubistTileWords(tile.size, channels, bits) - 1 - channels;
    set.words.resize(first + words, 0u);
    for (std::size_t k = 0; k < std::size_t(words) * 32 / bits; ++k) {
      const uint32_t q = uint32_t(std::fabs(std::sin(0.37 * double(k) + double(f))) * double((1u << bits) - 1));
      set.words[first + k * bits / 32] |= q << (k * bits % 32);
    }
  }
  return set;
}

// The geometry words of gridAsset's quads with face sizes `sizes` (each edge at the smaller).
inline std::vector<uint32_t> tileWords(const AssetBaseMesh& base, const std::vector<uint32_t>& sizes) {
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge;
  const auto key = [&](std::size_t f, int k) {
    const uint32_t a = base.quads[f][std::size_t(k)], b = base.quads[f][std::size_t((k + 1) % 4)];
    return std::pair(std::min(a, b), std::max(a, b));
  };
  for (std::size_t f = 0; f < sizes.size(); ++f)
    for (int k = 0; k < 4; ++k) {
      auto [it, first] = edge.emplace(key(f, k), sizes[f]);
      if (!first) it->second = std::min(it->second, sizes[f]);
    }
  std::vector<uint32_t> words;
  for (std::size_t f = 0; f < sizes.size(); ++f) {
    const auto& q = base.quads[f];
    words.push_back(displacement_sampling::cubistPackTile(sizes[f], quadEdgeFlags(q), edge.at(key(f, 0)), edge.at(key(f, 1)),
                                                          edge.at(key(f, 2)), edge.at(key(f, 3))));
  }
  return words;
}

// gridAsset(n) with tiles of resolution r, every other face r / 2 when `mixed`.
inline Asset displacedAsset(uint32_t n, uint32_t r, DisplacementMode mode, bool mixed = true) {
  Asset asset = gridAsset(n);
  std::vector<uint32_t> sizes;
  for (std::size_t f = 0; f < asset.base.quads.size(); ++f) sizes.push_back(mixed && f % 2 == 1 ? r / 2 : r);
  AssetDisplacement d;
  d.mode = mode;
  d.tiles = tileWords(asset.base, sizes);
  d.displacement = patternSet(d.tiles, mode == DisplacementMode::Vector ? 3 : 1, 0.01f);
  asset.displacement = d;
  return asset;
}

}  // namespace cubist::test
