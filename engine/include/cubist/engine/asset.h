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
#include <glm/vec4.hpp>

#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/paint_sampling.h"

namespace cubist {

// Version 2: quantised tiles of per-face resolution in word arrays, no normal map. Version 1
// files (half-float texture arrays) are refused with a message to re-bake.
inline constexpr uint32_t kAssetFormatVersion = 2;

// The coarse all-quad base mesh S_0 (counter-clockwise quads seen from outside).
struct AssetBaseMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<uint32_t, 4>> quads;
  // Per quad: the polycube surface square it came from (for colouring by patch / face).
  std::vector<uint32_t> quadSquare;
};

// ---- Displacement (displacement_sampling.h documents the tiles, storage and sampling) ----

enum class DisplacementMode : uint32_t {
  Vector = displacement_sampling::kCubistDisplacementVector,  // 3 channels d: p + d
  Normal = displacement_sampling::kCubistDisplacementNormal,  // 1 channel h: p + h * n
};

// One set of quantised tiles over the base faces (the displacement, a morph target, a
// target's weights): per face a run of 32-bit words (header, a bias per channel, the packed
// values of every tile level) at offsets[face], the runs back to back in face order.
struct AssetTileSet {
  uint32_t channels = 0;  // 1 or 3
  std::vector<uint32_t> words;
  // Derived on decoding (and by the encoder): where each face's run starts in `words`.
  std::vector<uint32_t> offsets;

  std::size_t bytes() const { return 4 * words.size(); }
};

struct AssetDisplacement {
  DisplacementMode mode = DisplacementMode::Vector;
  // One geometry word per base quad, in the quads' order (cubistPackTile: R, edge flags, E_k).
  std::vector<uint32_t> tiles;
  AssetTileSet displacement;  // 3 channels (Vector) or 1 (Normal)

  displacement_sampling::CubistTile tile(uint32_t face) const {
    return displacement_sampling::cubistUnpackTile(tiles[face]);
  }
};

// A morph target (docs/design/pipeline.md, "morph-target blending"): a vector displacement set
// B_i on the displacement's tiles (the same sizes and edge resolutions, its own quantisation). The targets share the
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
  AssetTileSet displacement;         // 3 channels, on AssetDisplacement::tiles
  // Chunk MWGT: 1 channel, every value in [0, 1], on the same tiles; shared texels identical.
  std::optional<AssetTileSet> weights;
};

// What the runtime needs to skip a face's patch that cannot be seen (chunk PBND, optional; see
// patch_bounds.h for how it is computed). A cone is a unit axis and the sine of its half
// angle; a sine of 1 or more means the normals span a half space or more (no cone).
struct AssetPatchBounds {
  // The box of the face's displacement vectors over every level of its tile (displacement
  // scale 1; in normal mode a cube of the largest |h|); all 0 without displacement.
  glm::vec3 displacementMin{0.0f};
  glm::vec3 displacementMax{0.0f};
  glm::vec4 bareCone{0.0f, 0.0f, 1.0f, 2.0f};       // of the ACC surface's triangles
  glm::vec4 displacedCone{0.0f, 0.0f, 1.0f, 2.0f};  // of the displaced surface's (scale 1)
};

// Per-texel heat maps of how good the bake is (chunk HEAT, optional; docs/asset-format.md and
// docs/design/heat-maps.md): one 1-channel set per measure on the displacement's tiles (the
// same sizes and edge resolutions), so the runtime samples them with the displacement's taps.
// Each texel holds the worst value over the part of the surface its footprint covers.
enum class HeatMeasure : uint32_t {
  Angle = 0,     // the map's angle distortion (sigma1 / sigma2 + sigma2 / sigma1) / 2, >= 1
  Area = 1,      // log2 of the map's area ratio sigma1 sigma2 (total areas made equal)
  Distance = 2,  // the reconstructed surface's distance to the input mesh, of its bbox diagonal
};
inline constexpr std::size_t kHeatMeasures = 3;
// Where the map folds a grid triangle over, its angle distortion counts as this (the largest
// stored value); stored values lie in these ranges, and the reader refuses others.
inline constexpr float kHeatFoldedAngle = 16.0f;
inline constexpr float kHeatRangeLow[kHeatMeasures] = {1.0f, -16.0f, 0.0f};
inline constexpr float kHeatRangeHigh[kHeatMeasures] = {kHeatFoldedAngle, 16.0f, 1.0f};
const char* heatMeasureName(HeatMeasure measure);  // "angle", "area", "distance"
struct AssetHeatMaps {
  std::array<AssetTileSet, kHeatMeasures> sets;  // indexed by HeatMeasure
  const AssetTileSet& set(HeatMeasure measure) const { return sets[static_cast<std::size_t>(measure)]; }
};

// Where each base face lies on the polycube P (chunk PCUB, optional; the bake leaves it out, and
// cubist-paint --polycube adds it, as painting onto P needs it). S_0 is P's surface with every square split base_split x base_split, its
// vertices moved onto M, so P's point of (face, u, v) is the bilinear blend of the face's four
// corners here (P's squares are flat and split evenly).
struct AssetPolycube {
  std::vector<glm::vec3> positions;    // per base vertex: its point on P
  std::vector<glm::ivec3> squareCell;  // per polycube square (the values of BQSQ): its filled cell
};

// Per-texel paint (chunk PANT, optional; paint_sampling.h documents the layout): one
// resolution for every face, RGBA8 words, nothing stored for a face nobody painted.
struct AssetPaint {
  uint32_t resolution = 0;  // R: a face's paint has (R + 1)^2 texels
  // Per base face: where its (R + 1)^2 words start in `texels`, or kCubistNoPaint.
  std::vector<uint32_t> faceOffset;
  std::vector<uint32_t> texels;

  uint32_t texelsPerFace() const { return (resolution + 1) * (resolution + 1); }
};

struct Asset {
  AssetBaseMesh base;
  // JSON text: inputs' content hashes, bake settings, metrics. Always a JSON object.
  std::string metadataJson = "{}";
  // Per-face displacement tiles (chunks DHDR, DTIL, DMAP, all or none).
  std::optional<AssetDisplacement> displacement;
  // Morph targets (chunk MTGT, and MWGT after it for per-texel weights; needs vector
  // displacement). Names are unique.
  std::vector<AssetMorphTarget> morphTargets;
  // Per base quad, in the quads' order (chunk PBND); empty when the asset has none.
  std::vector<AssetPatchBounds> patchBounds;
  // Heat maps (chunk HEAT; needs displacement); none in assets baked before them.
  std::optional<AssetHeatMaps> heatMaps;
  // P's point of every base vertex and the cell of every square (chunk PCUB); none unless a
  // painting tool added it.
  std::optional<AssetPolycube> polycube;
  // Painted colour (chunk PANT); none until something is painted.
  std::optional<AssetPaint> paint;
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
