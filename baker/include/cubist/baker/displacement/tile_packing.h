#pragma once
// Packing per-face tiles (displacement.h) into texture-array layers with full mip chains,
// by the slot scheme of displacement_sampling.h, and exporting the arrays as EXR.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "cubist/baker/displacement/displacement.h"
#include "cubist/engine/asset.h"

namespace cubist {

struct TileLayout {
  uint32_t layerSize = 0;      // power of two
  uint32_t layers = 0;
  uint32_t tilesPerLayer = 0;  // slots that fit at every tile level
};

// Slots of a layer `layerSize` wide that fit at every level of a tile of resolution r.
uint32_t slotsPerLayer(uint32_t layerSize, uint32_t r);

// The smallest square power-of-two layer (up to maxLayerSize) that holds all tiles in one
// layer, else maxLayerSize-wide layers, as many as needed (at most maxLayers). Throws
// InputError when even that does not hold them, naming --tile.
TileLayout chooseTileLayout(std::size_t tiles, uint32_t r, uint32_t maxLayerSize = 2048,
                            uint32_t maxLayers = 2048);

// mips[m]: every face's tile at level m (buildTileMips). Converts to half floats, places face
// f in slot f % tilesPerLayer of layer f / tilesPerLayer, fills the texture levels below the
// tiles' last one with 2x2 averages.
AssetTextureArray packTileArray(const std::vector<FaceTiles>& mips, const TileLayout& layout);

// The whole displacement part of an asset: tile records (edge flags from base's quads) and
// both arrays.
AssetDisplacement packDisplacement(const std::vector<std::array<uint32_t, 4>>& quads,
                                   DisplacementMode mode, const std::vector<FaceTiles>& displacementMips,
                                   const std::vector<FaceTiles>& normalMips);


}  // namespace cubist
