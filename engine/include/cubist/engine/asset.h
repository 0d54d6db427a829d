#pragma once
// The .cubist asset (docs/design/pipeline.md, "The asset"): a fixed header, then tagged chunks,
// each with its size and an XXH3-64 checksum. Readers verify every size and checksum before
// they use a byte; writers write a temporary file and rename it into place.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/engine/displacement_sampling.h"

namespace cubist {

inline constexpr uint32_t kAssetFormatVersion = 1;

// The coarse all-quad base mesh S_0 (counter-clockwise quads seen from outside).
struct AssetBaseMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<uint32_t, 4>> quads;
  // Per quad: the polycube surface square it came from (for colouring by patch / face).
  std::vector<uint32_t> quadSquare;
};

// ---- Displacement (displacement_sampling.h documents the tiles, packing and sampling) ----

// One base face's tile: layer, slot, size, levels, edge flags, layer size, level-0 origin.
using DisplacementTile = displacement_sampling::CubistTile;
static_assert(sizeof(DisplacementTile) == 32, "DisplacementTile mirrors a 32-byte std430 struct");

enum class DisplacementMode : uint32_t {
  Vector = displacement_sampling::kCubistDisplacementVector,  // RGB16F d: p + d
  Normal = displacement_sampling::kCubistDisplacementNormal,  // R16F h: p + h * n
};

// A 2D texture array of IEEE half floats (as their bit patterns) with a full mip chain.
struct AssetTextureArray {
  uint32_t layerSize = 0;  // width = height of a layer at level 0, a power of two
  uint32_t layers = 0;
  uint32_t channels = 0;   // 1 or 3
  // levels[m]: layer by layer, row (y) by row, texel (x) by texel, channel by channel;
  // layers * (layerSize >> m)^2 * channels halves. levels.size() == log2(layerSize) + 1.
  std::vector<std::vector<uint16_t>> levels;

  uint32_t levelSize(uint32_t level) const { return layerSize >> level; }
  // Index of channel 0 of texel (x, y) of `layer` in levels[level].
  std::size_t texelIndex(uint32_t level, uint32_t layer, uint32_t x, uint32_t y) const {
    const std::size_t size = levelSize(level);
    return ((std::size_t(layer) * size + y) * size + x) * channels;
  }
};

struct AssetDisplacement {
  DisplacementMode mode = DisplacementMode::Vector;
  uint32_t tileSize = 0;                // R, the same for every face
  std::vector<DisplacementTile> tiles;  // one per base quad, in the quads' order
  AssetTextureArray displacement;       // 3 channels (Vector) or 1 (Normal)
  AssetTextureArray normals;            // 3 channels: unit object-space normals of the mesh
};

// A morph target (docs/design/pipeline.md, "morph-target blending"): a vector displacement set
// B_i with the layout of the displacement array (same layer size, layers and tiles). The targets share the
// base mesh S_0 and its tiles: B_i is the difference between phi_i (the polycube map of the
// target's mesh) and the ACC surface of this asset's S_0, so the displaced point is
// p + (1 - sum w) D + sum w_i B_i for the base displacement D.
//
// A target may carry per-texel weights m_i (painted over its mesh, carried through its map):
// the blend then uses w_i m_i(u, v) in place of w_i, so the global weight scales a painted
// mask (displacement_sampling.h, cubistMaskedMorphWeights). Without them m_i = 1.
inline constexpr std::size_t kMaxMorphTargets = 64;      // in an asset
inline constexpr std::size_t kMaxMorphTargetName = 128;  // bytes of UTF-8
struct AssetMorphTarget {
  std::string name;                  // the target mesh's file stem: non-empty, no '=', no controls
  AssetTextureArray displacement;    // 3 channels, the layout of AssetDisplacement::displacement
  // Chunk MWGT: 1 channel, every value in [0, 1], the same layout; shared texels identical.
  std::optional<AssetTextureArray> weights;
};

struct Asset {
  AssetBaseMesh base;
  // JSON text: inputs' content hashes, bake settings, metrics. Always a JSON object.
  std::string metadataJson = "{}";
  // Per-face displacement and normal tiles (chunks DHDR, DTIL, DMAP, NMAP, all or none).
  std::optional<AssetDisplacement> displacement;
  // Morph targets (chunk MTGT, and MWGT after it for per-texel weights; needs vector
  // displacement). Names are unique.
  std::vector<AssetMorphTarget> morphTargets;
};

// Throws InputError naming `path` on any I/O failure. Atomic: either the whole file appears
// at `path` or nothing changes there.
void writeAsset(const std::filesystem::path& path, const Asset& asset);
std::vector<uint8_t> encodeAsset(const Asset& asset);

// Throws InputError (naming `sourceName` and what is damaged) for any file that is not a
// complete, undamaged asset of a supported version. Never reads out of bounds.
Asset readAsset(const std::filesystem::path& path);
Asset decodeAsset(std::span<const uint8_t> bytes, const std::string& sourceName);

}  // namespace cubist
