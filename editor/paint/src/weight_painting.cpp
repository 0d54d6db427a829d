// Painting a morph target's per-texel weights (weight_painting.h).
#include "cubist/paint/weight_painting.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist::paint {
namespace {

namespace ds = displacement_sampling;

constexpr int kWeightExponent = -7;  // the baker's grid of 1/128 for painted weights
constexpr float kWeightSteps = 128.0f;

// Every value of every level of a face's run, decoded, in the run's order.
std::vector<float> decodeRun(const AssetTileSet& set, const ds::CubistTile& tile, uint32_t face) {
  std::vector<float> values;
  for (uint32_t m = 0; m < tile.levels; ++m) {
    const uint32_t r = tile.size >> m;
    for (uint32_t j = 0; j <= r; ++j)
      for (uint32_t i = 0; i <= r; ++i) values.push_back(tileValue(set, tile, face, m, i, j, 0));
  }
  return values;
}

// A run on the 1/128 grid, 8 bits, bias 0: q = 128 v for v in [0, 1].
void encodeRun(const std::vector<float>& values, std::vector<uint32_t>& words) {
  words.push_back(ds::cubistTileHeader(1u, kWeightExponent));
  words.push_back(std::bit_cast<uint32_t>(0.0f));
  const std::size_t first = words.size();
  words.resize(first + (values.size() * 8 + 31) / 32, 0u);
  for (std::size_t k = 0; k < values.size(); ++k)
    words[first + k / 4] |= uint32_t(std::lround(values[k] * kWeightSteps)) << (8 * (k % 4));
}

AssetTileSet onesSet(const AssetDisplacement& d) {
  AssetTileSet set;
  set.channels = 1;
  for (uint32_t f = 0; f < d.tiles.size(); ++f) {
    const ds::CubistTile tile = d.tile(f);
    set.offsets.push_back(uint32_t(set.words.size()));
    encodeRun(std::vector<float>(ds::cubistTileLevelStart(tile.size, tile.levels, 1), 1.0f), set.words);
  }
  return set;
}

float falloff(float x, float hardness) {
  if (x <= hardness) return 1.0f;
  const float t = (x - hardness) / (1.0f - hardness);
  return 1.0f - t * t * (3.0f - 2.0f * t);
}

}  // namespace

StampResult stampMorphWeights(Asset& asset, uint32_t target, const PaintSurface& surface, const glm::vec3& centre,
                              const BrushSettings& brush, float weight, const std::vector<bool>& hidden) {
  checkBrush(brush);
  if (target >= asset.morphTargets.size())
    throw InputError("morph target " + std::to_string(target) + " does not exist (the asset has " +
                     std::to_string(asset.morphTargets.size()) + "); bake it with a second --mesh");
  if (!(weight >= 0.0f && weight <= 1.0f))
    throw InputError("the painted weight is " + std::to_string(weight) + "; give one in [0, 1]");
  CUBIST_ASSERT(asset.displacement && asset.displacement->mode == DisplacementMode::Vector,
                "the reader refuses morph targets without vector displacement");
  const AssetDisplacement& d = *asset.displacement;
  const uint32_t res = surface.resolution();
  CUBIST_ASSERT(res % kWeightSurfaceResolution == 0, "weights are painted on a surface every tile size divides");
  AssetMorphTarget& morph = asset.morphTargets[target];
  if (!morph.weights) morph.weights = onesSet(d);
  const AssetTileSet& old = *morph.weights;
  const float radius = brush.radius * surface.diagonal();
  AssetTileSet next;
  next.channels = 1;
  StampResult result;
  for (uint32_t f = 0; f < d.tiles.size(); ++f) {
    const ds::CubistTile tile = d.tile(f);
    const bool near = glm::length(glm::max(glm::max(surface.boxLow(f) - centre, centre - surface.boxHigh(f)),
                                           glm::vec3(0.0f))) < radius;
    next.offsets.push_back(uint32_t(next.words.size()));
    std::vector<float> values;
    bool changed = false;
    if (near) {
      values = decodeRun(old, tile, f);
      const bool faceHidden = !hidden.empty() && hidden[f];
      std::size_t k = 0;
      for (uint32_t m = 0; m < tile.levels; ++m) {
        const uint32_t r = tile.size >> m;
        for (uint32_t j = 0; j <= r; ++j)
          for (uint32_t i = 0; i <= r; ++i, ++k) {
            if (faceHidden && i != 0 && j != 0 && i != r && j != r) continue;
            const float dist = glm::length(surface.texelPoint(f, i * (res / r), j * (res / r)) - centre);
            if (dist >= radius) continue;
            const float s = brush.opacity * falloff(dist / radius, brush.hardness);
            const float v = std::round((values[k] + (weight - values[k]) * s) * kWeightSteps) / kWeightSteps;
            if (v == values[k]) continue;
            values[k] = v;
            changed = true;
            result.texels += m == 0;
          }
      }
    }
    if (changed) {
      encodeRun(values, next.words);
      ++result.faces;
    } else {  // the run as it was
      const uint32_t end = f + 1 < d.tiles.size() ? old.offsets[f + 1] : uint32_t(old.words.size());
      next.words.insert(next.words.end(), old.words.begin() + old.offsets[f], old.words.begin() + end);
    }
  }
  morph.weights = std::move(next);
  return result;
}

}  // namespace cubist::paint
