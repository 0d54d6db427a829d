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
#include <vector>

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

inline uint32_t levelCount(uint32_t size) {
  uint32_t levels = 1;
  while ((size >> levels) != 0) ++levels;
  return levels;
}

inline AssetTextureArray patternArray(uint32_t layerSize, uint32_t layers, uint32_t channels, float scale) {
  AssetTextureArray a;
  a.layerSize = layerSize;
  a.layers = layers;
  a.channels = channels;
  for (uint32_t m = 0; m < levelCount(layerSize); ++m) {
    std::vector<uint16_t>& level = a.levels.emplace_back();
    const std::size_t n = std::size_t(layers) * (layerSize >> m) * (layerSize >> m) * channels;
    for (std::size_t i = 0; i < n; ++i)
      level.push_back(floatToHalf(scale * std::sin(0.37f * float(i) + float(m))));
  }
  return a;
}

// gridAsset(n) with tiles of resolution r in layers `layerSize` wide.
inline Asset displacedAsset(uint32_t n, uint32_t r, uint32_t layerSize, DisplacementMode mode) {
  Asset asset = gridAsset(n);
  AssetDisplacement d;
  d.mode = mode;
  d.tileSize = r;
  uint32_t perLayer = UINT32_MAX;
  for (uint32_t m = 0; m < displacement_sampling::cubistTileLevelCount(r); ++m) {
    const uint32_t side = displacement_sampling::cubistTileColumns(layerSize, r, m);
    perLayer = std::min(perLayer, side * side);
  }
  const auto faces = uint32_t(asset.base.quads.size());
  const uint32_t layers = (faces + perLayer - 1) / perLayer;
  for (uint32_t f = 0; f < faces; ++f) {
    const auto& q = asset.base.quads[f];
    DisplacementTile t{f / perLayer, f % perLayer, r, displacement_sampling::cubistTileLevelCount(r),
                       (q[0] > q[1] ? 1u : 0u) | (q[1] > q[2] ? 2u : 0u) | (q[3] > q[2] ? 4u : 0u) |
                           (q[0] > q[3] ? 8u : 0u),
                       layerSize, 0, 0};
    displacement_sampling::cubistTileOrigin(t, 0, t.offsetX, t.offsetY);
    d.tiles.push_back(t);
  }
  d.displacement = patternArray(layerSize, layers, mode == DisplacementMode::Vector ? 3 : 1, 0.01f);
  d.normals = patternArray(layerSize, layers, 3, 1.0f);
  asset.displacement = d;
  return asset;
}

}  // namespace cubist::test
