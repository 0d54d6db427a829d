// Tile packing (tile_packing.h) by displacement_sampling.h's slot grids.
#include "cubist/baker/displacement/tile_packing.h"

#include <algorithm>

#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace ds = displacement_sampling;

namespace {
uint32_t levelCount(uint32_t size) {
  uint32_t levels = 1;
  while ((size >> levels) != 0) ++levels;
  return levels;
}
}  // namespace

uint32_t slotsPerLayer(uint32_t layerSize, uint32_t r) {
  uint64_t slots = UINT32_MAX;
  for (uint32_t m = 0; m < ds::cubistTileLevelCount(r); ++m) {
    const uint64_t perSide = (layerSize >> m) / ds::cubistTilePitch(r, m);
    slots = std::min(slots, perSide * perSide);
  }
  return uint32_t(slots);
}

TileLayout chooseTileLayout(std::size_t tiles, uint32_t r, uint32_t maxLayerSize, uint32_t maxLayers) {
  CUBIST_ASSERT(tiles > 0 && r >= 1, "there are tiles to pack");
  for (uint32_t size = 1; size <= maxLayerSize; size *= 2) {
    const uint32_t slots = slotsPerLayer(size, r);
    if (slots >= tiles) return {size, 1, slots};
  }
  const uint32_t slots = slotsPerLayer(maxLayerSize, r);
  const std::size_t layers = slots == 0 ? SIZE_MAX : (tiles + slots - 1) / slots;
  if (layers > maxLayers)
    throw InputError("--tile " + std::to_string(r) + ": " + std::to_string(tiles) +
                     " tiles do not fit in " + std::to_string(maxLayers) + " layers of " +
                     std::to_string(maxLayerSize) + "x" + std::to_string(maxLayerSize) +
                     " texels; choose a smaller --tile");
  return {maxLayerSize, uint32_t(layers), slots};
}

AssetTextureArray packTileArray(const std::vector<FaceTiles>& mips, const TileLayout& layout) {
  CUBIST_ASSERT(!mips.empty(), "tiles have level 0");
  const uint32_t r = mips.front().size, ch = mips.front().channels;
  const std::size_t faces = mips.front().data.size() / (std::size_t(r + 1) * (r + 1) * ch);
  AssetTextureArray array;
  array.layerSize = layout.layerSize;
  array.layers = layout.layers;
  array.channels = ch;
  const uint32_t levels = levelCount(layout.layerSize);
  array.levels.resize(levels);
  for (uint32_t m = 0; m < levels; ++m)
    array.levels[m].assign(std::size_t(layout.layers) * array.levelSize(m) * array.levelSize(m) * ch, 0);
  CUBIST_ASSERT(mips.size() == ds::cubistTileLevelCount(r), "the tile's levels");
  for (uint32_t m = 0; m < mips.size(); ++m) {
    const FaceTiles& tiles = mips[m];
    const uint32_t rm = tiles.size;
    std::vector<uint16_t>& out = array.levels[m];
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < faces; ++f) {
      ds::CubistTile tile{uint32_t(f / layout.tilesPerLayer), uint32_t(f % layout.tilesPerLayer), r,
                          uint32_t(mips.size()), 0, layout.layerSize, 0, 0};
      uint32_t x0 = 0, y0 = 0;
      ds::cubistTileOrigin(tile, m, x0, y0);
      for (uint32_t j = 0; j <= rm; ++j)
        for (uint32_t i = 0; i <= rm; ++i) {
          const float* t = tiles.at(f, i, j);
          const std::size_t at = array.texelIndex(m, tile.layer, x0 + i, y0 + j);
          for (uint32_t c = 0; c < ch; ++c) out[at + c] = floatToHalf(t[c]);
        }
    }
  }
  // Texture levels below the tiles: plain 2x2 averages, so that the chain is complete.
  for (uint32_t m = uint32_t(mips.size()); m < levels; ++m) {
    const uint32_t size = array.levelSize(m);
    for (uint32_t l = 0; l < array.layers; ++l)
      for (uint32_t y = 0; y < size; ++y)
        for (uint32_t x = 0; x < size; ++x)
          for (uint32_t c = 0; c < ch; ++c) {
            float s = 0.0f;
            for (uint32_t k = 0; k < 4; ++k)
              s += halfToFloat(array.levels[m - 1][array.texelIndex(m - 1, l, 2 * x + (k & 1), 2 * y + (k >> 1)) + c]);
            array.levels[m][array.texelIndex(m, l, x, y) + c] = floatToHalf(0.25f * s);
          }
  }
  return array;
}

AssetDisplacement packDisplacement(const std::vector<std::array<uint32_t, 4>>& quads,
                                   DisplacementMode mode, const std::vector<FaceTiles>& displacementMips,
                                   const std::vector<FaceTiles>& normalMips) {
  const uint32_t r = displacementMips.front().size;
  const TileLayout layout = chooseTileLayout(quads.size(), r);
  AssetDisplacement d;
  d.mode = mode;
  d.tileSize = r;
  d.tiles.resize(quads.size());
  for (std::size_t f = 0; f < quads.size(); ++f) {
    const auto& q = quads[f];
    DisplacementTile& tile = d.tiles[f];
    tile = {uint32_t(f / layout.tilesPerLayer), uint32_t(f % layout.tilesPerLayer), r,
            uint32_t(displacementMips.size()),
            (q[0] > q[1] ? 1u : 0u) | (q[1] > q[2] ? 2u : 0u) | (q[3] > q[2] ? 4u : 0u) | (q[0] > q[3] ? 8u : 0u),
            layout.layerSize, 0, 0};
    ds::cubistTileOrigin(tile, 0, tile.offsetX, tile.offsetY);
  }
  d.displacement = packTileArray(displacementMips, layout);
  d.normals = packTileArray(normalMips, layout);
  return d;
}

}  // namespace cubist
