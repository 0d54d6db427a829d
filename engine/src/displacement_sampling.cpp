// The CPU mirror of displacement_sampling.h: half floats, and sampling an asset's tiles with
// the header's own taps and blend.
#include "cubist/engine/displacement_sampling.h"

#include <bit>
#include <cstring>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"

namespace cubist {

uint16_t floatToHalf(float value) {
  const uint32_t bits = std::bit_cast<uint32_t>(value);
  const uint32_t sign = (bits >> 16) & 0x8000u;
  const uint32_t exponent = (bits >> 23) & 0xffu;
  uint32_t mantissa = bits & 0x7fffffu;
  if (exponent == 0xffu) {  // infinity or NaN (keep a quiet NaN a NaN)
    return static_cast<uint16_t>(sign | 0x7c00u | (mantissa != 0 ? 0x200u | (mantissa >> 13) : 0u));
  }
  const int e = int(exponent) - 127 + 15;
  if (e >= 31) return static_cast<uint16_t>(sign | 0x7c00u);  // overflow
  if (e <= 0) {
    // Subnormal half (or zero): value = mantissa' * 2^-24.
    if (e < -10) return static_cast<uint16_t>(sign);
    mantissa |= 0x800000u;  // the implicit bit
    const uint32_t shift = uint32_t(14 - e);  // 14..24
    uint32_t half = mantissa >> shift;
    const uint32_t rest = mantissa & ((1u << shift) - 1u);
    const uint32_t halfway = 1u << (shift - 1);
    if (rest > halfway || (rest == halfway && (half & 1u) != 0)) ++half;
    return static_cast<uint16_t>(sign | half);
  }
  uint32_t half = (uint32_t(e) << 10) | (mantissa >> 13);
  const uint32_t rest = mantissa & 0x1fffu;
  if (rest > 0x1000u || (rest == 0x1000u && (half & 1u) != 0)) ++half;  // may carry into exp
  return static_cast<uint16_t>(sign | half);
}

float halfToFloat(uint16_t half) {
  const uint32_t sign = uint32_t(half & 0x8000u) << 16;
  const uint32_t exponent = (half >> 10) & 0x1fu;
  uint32_t mantissa = half & 0x3ffu;
  uint32_t bits = 0;
  if (exponent == 0x1fu) {
    bits = sign | 0x7f800000u | (mantissa << 13);
  } else if (exponent != 0) {
    bits = sign | ((exponent + 127 - 15) << 23) | (mantissa << 13);
  } else if (mantissa == 0) {
    bits = sign;
  } else {  // subnormal: normalise
    int e = -1;
    do {
      ++e;
      mantissa <<= 1;
    } while ((mantissa & 0x400u) == 0);
    bits = sign | (uint32_t(127 - 15 - e) << 23) | ((mantissa & 0x3ffu) << 13);
  }
  return std::bit_cast<float>(bits);
}

float tileValue(const AssetTileSet& set, const displacement_sampling::CubistTile& tile, uint32_t face,
                uint32_t level, uint32_t i, uint32_t j, uint32_t c) {
  namespace ds = displacement_sampling;
  CUBIST_ASSERT(face < set.offsets.size(), "the set's offsets are derived (decodeAsset or the encoder)");
  CUBIST_ASSERT(level < tile.levels && i <= (tile.size >> level) && j <= (tile.size >> level) && c < set.channels,
                "taps lie inside the tile");
  const uint32_t at = set.offsets[face];
  const uint32_t header = set.words[at];
  const uint32_t bits = ds::cubistTileValueBits(header);
  uint32_t word = 0, shift = 0;
  ds::cubistTexelAddress(tile.size, set.channels, bits, level, i, j, c, word, shift);
  const std::size_t index = std::size_t(at) + 1 + set.channels + word;
  CUBIST_ASSERT(index < set.words.size(), "taps lie inside the set");
  const uint32_t q = (set.words[index] >> shift) & ((1u << bits) - 1u);
  return ds::cubistDecodeTexel(std::bit_cast<float>(set.words[at + 1 + c]), ds::cubistTileExponent(header), q);
}

namespace {

glm::vec3 fetch(const AssetTileSet& set, const displacement_sampling::CubistTile& tile, uint32_t face,
                uint32_t level, uint32_t i, uint32_t j) {
  glm::vec3 value(0.0f);
  for (uint32_t c = 0; c < set.channels && c < 3; ++c) value[int(c)] = tileValue(set, tile, face, level, i, j, c);
  return value;
}

struct Texels {
  glm::vec3 t00, t10, t01, t11;
};

Texels fetchTaps(const AssetTileSet& set, const displacement_sampling::CubistTile& tile, uint32_t face,
                 const displacement_sampling::CubistTaps& taps) {
  return {fetch(set, tile, face, taps.level, taps.i0, taps.j0), fetch(set, tile, face, taps.level, taps.i1, taps.j0),
          fetch(set, tile, face, taps.level, taps.i0, taps.j1), fetch(set, tile, face, taps.level, taps.i1, taps.j1)};
}

glm::vec3 sampleSet(const Asset& asset, const AssetTileSet& set, uint32_t face, float u, float v, float density) {
  namespace ds = displacement_sampling;
  CUBIST_ASSERT(asset.displacement.has_value(), "the asset has displacement");
  CUBIST_ASSERT(face < asset.displacement->tiles.size(), "face within the tiles");
  const ds::CubistTile tile = asset.displacement->tile(face);
  const ds::CubistTaps taps = ds::cubistDisplacementTaps(tile, u, v, density);
  const Texels t = fetchTaps(set, tile, face, taps);
  return ds::cubistBlendTaps(t.t00, t.t10, t.t01, t.t11, taps);
}

}  // namespace

glm::vec3 sampleDisplacement(const Asset& asset, uint32_t face, float u, float v, float density) {
  CUBIST_ASSERT(asset.displacement.has_value(), "the asset has displacement");
  return sampleSet(asset, asset.displacement->displacement, face, u, v, density);
}

glm::vec3 displacedPosition(const Asset& asset, const AccPatches& patches, uint32_t face, float u,
                            float v, float density) {
  const AccSample s = evaluate(patches, face, u, v);
  const glm::vec3 d = sampleDisplacement(asset, face, u, v, density);
  return displacement_sampling::cubistApplyDisplacement(
      static_cast<uint32_t>(asset.displacement->mode), s.position, s.normal, d);
}

glm::vec3 displacedNormal(const Asset& asset, const AccPatches& patches, uint32_t face, float u, float v,
                          float density) {
  namespace ds = displacement_sampling;
  const AccSample s = evaluate(patches, face, u, v);
  const ds::CubistTile tile = asset.displacement->tile(face);
  const ds::CubistTaps taps = ds::cubistCellTaps(tile, u, v, density);
  const Texels t = fetchTaps(asset.displacement->displacement, tile, face, taps);
  glm::vec3 du, dv;
  ds::cubistBlendTapsGradient(t.t00, t.t10, t.t01, t.t11, taps, du, dv);
  return ds::cubistDisplacedNormal(static_cast<uint32_t>(asset.displacement->mode), s.du, s.dv, s.normal, du, dv);
}

glm::vec3 displacedPosition(const Asset& asset, const AccPatches& patches, uint32_t face, float u,
                            float v, float density, const MorphBlend& morph) {
  CUBIST_ASSERT(asset.displacement && asset.displacement->mode == DisplacementMode::Vector,
                "morph targets blend vector displacement");
  CUBIST_ASSERT(morph.count <= 4, "at most four morph targets");
  const AccSample s = evaluate(patches, face, u, v);
  const glm::vec3 d = sampleDisplacement(asset, face, u, v, density);
  glm::vec3 b[4] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
  glm::vec4 w(0.0f);
  glm::vec4 m(1.0f);
  for (uint32_t t = 0; t < morph.count; ++t) {
    CUBIST_ASSERT(morph.targets[t] < asset.morphTargets.size(), "morph target index in range");
    const AssetMorphTarget& target = asset.morphTargets[morph.targets[t]];
    b[t] = sampleSet(asset, target.displacement, face, u, v, density);
    w[int(t)] = morph.weights[int(t)];
    if (target.weights) m[int(t)] = sampleSet(asset, *target.weights, face, u, v, density).x;
  }
  w = displacement_sampling::cubistMaskedMorphWeights(w, m);
  return displacement_sampling::cubistApplyVectorDisplacement(
      s.position, displacement_sampling::cubistMorphBlend(d, w, b[0], b[1], b[2], b[3]));
}

}  // namespace cubist
