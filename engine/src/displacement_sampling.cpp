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

namespace {

glm::vec3 fetch(const AssetTextureArray& array, uint32_t layer, uint32_t level, uint32_t x,
                uint32_t y) {
  CUBIST_ASSERT(level < array.levels.size() && x < array.levelSize(level) &&
                    y < array.levelSize(level) && layer < array.layers,
                "taps lie inside the texture array");
  const std::vector<uint16_t>& data = array.levels[level];
  const std::size_t i = array.texelIndex(level, layer, x, y);
  glm::vec3 value(0.0f);
  for (uint32_t c = 0; c < array.channels && c < 3; ++c) value[int(c)] = halfToFloat(data[i + c]);
  return value;
}

glm::vec3 sampleArray(const Asset& asset, const AssetTextureArray& array, uint32_t face, float u,
                      float v, uint32_t level) {
  namespace ds = displacement_sampling;
  CUBIST_ASSERT(asset.displacement.has_value(), "the asset has displacement");
  CUBIST_ASSERT(face < asset.displacement->tiles.size(), "face within the tiles");
  const ds::CubistTile& tile = asset.displacement->tiles[face];
  const ds::CubistTaps taps = ds::cubistDisplacementTaps(tile, u, v, level);
  return ds::cubistBlendTaps(fetch(array, tile.layer, taps.level, taps.x0, taps.y0),
                             fetch(array, tile.layer, taps.level, taps.x1, taps.y0),
                             fetch(array, tile.layer, taps.level, taps.x0, taps.y1),
                             fetch(array, tile.layer, taps.level, taps.x1, taps.y1), taps);
}

}  // namespace

glm::vec3 sampleDisplacement(const Asset& asset, uint32_t face, float u, float v, uint32_t level) {
  CUBIST_ASSERT(asset.displacement.has_value(), "the asset has displacement");
  return sampleArray(asset, asset.displacement->displacement, face, u, v, level);
}

glm::vec3 sampleNormalMap(const Asset& asset, uint32_t face, float u, float v, uint32_t level) {
  CUBIST_ASSERT(asset.displacement.has_value(), "the asset has displacement");
  return sampleArray(asset, asset.displacement->normals, face, u, v, level);
}

glm::vec3 displacedPosition(const Asset& asset, const AccPatches& patches, uint32_t face, float u,
                            float v, uint32_t level) {
  const AccSample s = evaluate(patches, face, u, v);
  const glm::vec3 d = sampleDisplacement(asset, face, u, v, level);
  return displacement_sampling::cubistApplyDisplacement(
      static_cast<uint32_t>(asset.displacement->mode), s.position, s.normal, d);
}

glm::vec3 displacedPosition(const Asset& asset, const AccPatches& patches, uint32_t face, float u,
                            float v, uint32_t level, const MorphBlend& morph) {
  CUBIST_ASSERT(asset.displacement && asset.displacement->mode == DisplacementMode::Vector,
                "morph targets blend vector displacement");
  CUBIST_ASSERT(morph.count <= 4, "at most four morph targets");
  const AccSample s = evaluate(patches, face, u, v);
  const glm::vec3 d = sampleDisplacement(asset, face, u, v, level);
  glm::vec3 b[4] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
  glm::vec4 w(0.0f);
  glm::vec4 m(1.0f);
  for (uint32_t t = 0; t < morph.count; ++t) {
    CUBIST_ASSERT(morph.targets[t] < asset.morphTargets.size(), "morph target index in range");
    const AssetMorphTarget& target = asset.morphTargets[morph.targets[t]];
    b[t] = sampleArray(asset, target.displacement, face, u, v, level);
    w[int(t)] = morph.weights[int(t)];
    if (target.weights) m[int(t)] = sampleArray(asset, *target.weights, face, u, v, level).x;
  }
  w = displacement_sampling::cubistMaskedMorphWeights(w, m);
  return displacement_sampling::cubistApplyVectorDisplacement(
      s.position, displacement_sampling::cubistMorphBlend(d, w, b[0], b[1], b[2], b[3]));
}

}  // namespace cubist
