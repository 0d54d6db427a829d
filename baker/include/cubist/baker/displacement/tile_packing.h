#pragma once
// From float tiles to the asset's compact tiles (displacement_sampling.h, "Storage"): each
// face's resolution chosen by the detail it holds, its values quantised on one grid per set.
#include <cstdint>
#include <vector>

#include "cubist/baker/displacement/displacement.h"
#include "cubist/engine/asset.h"

namespace cubist {

struct TileSizeOptions {
  // The largest distance, in object units, between a face's fine displaced surface and the
  // same surface rebuilt from a coarser tile of it; the coarsest tile within it is kept.
  double maxError = 0.0;
  uint32_t minSize = displacement_sampling::kCubistTileMinResolution;
  // With M's unit normals at the fine texels (3 channels): an error's part along the normal
  // counts whole, its part along M only at tangentialShare. A rebuilt point moved along M stays
  // near M (to second order in the move, at M's curvature); it is the move off M that shows.
  const FaceTiles* normals = nullptr;
  double tangentialShare = 0.25;
};

// Per face the smallest power-of-two resolution from options.minSize to fine.size whose
// tile (every (fine.size / r)-th texel of the fine one), bilinearly interpolated, stays within
// options.maxError of every fine texel (the distance of the 3-vectors, or of the heights).
std::vector<uint32_t> chooseTileSizes(const FaceTiles& fine, const TileSizeOptions& options);

// The geometry words of asset chunk DTIL (cubistPackTile): size, edge flags, edge sizes.
std::vector<uint32_t> packTileGeometry(const QuadMesh& base, const std::vector<uint32_t>& sizes);

// Quantises every value of the chains to the nearest multiple of 2^exponent, the largest
// power of two at most `step` (one grid for the whole set, so that a shared texel is the same
// integer in every face), and packs each face's run with the narrowest width (4, 8 or 16 bits)
// that holds its range. Where a face's range would need more than 16 bits the grid is
// coarsened for the whole set. `largestError` gets the largest |decoded - value|.
struct EncodedTileSet {
  AssetTileSet set;
  int exponent = 0;
  double largestError = 0.0;
  std::size_t values[3] = {0, 0, 0};  // values stored at 4, 8 and 16 bits
};
EncodedTileSet encodeTileSet(const TileChains& chains, double step);

}  // namespace cubist
