#include "displacement_textures.h"

#include <algorithm>
#include <span>
#include <utility>

#include "cubist/shaders/patch_interface.h"

#include "cubist/engine/error.h"

namespace cubist::vk {
namespace {

// A set as the shaders read it at `start`: one absolute run index per face, then the runs.
void appendSet(std::vector<uint32_t>& words, const AssetTileSet& set) {
  const auto start = static_cast<uint32_t>(words.size());
  const auto runs = start + static_cast<uint32_t>(set.offsets.size());
  for (const uint32_t offset : set.offsets) words.push_back(runs + offset);
  words.insert(words.end(), set.words.begin(), set.words.end());
}

Buffer storageBuffer(const Device& device, const std::vector<uint32_t>& words) {
  return createDeviceBuffer(device, std::as_bytes(std::span<const uint32_t>(words)), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

// The paint as the fragment stage reads it at `start`: R, one absolute index per face, the words.
void appendPaint(std::vector<uint32_t>& words, const AssetPaint& paint) {
  words.push_back(paint.resolution);
  const auto runs = static_cast<uint32_t>(words.size() + paint.faceOffset.size());
  for (const uint32_t offset : paint.faceOffset) words.push_back(offset == CUBIST_NO_SET ? CUBIST_NO_SET : runs + offset);
  words.insert(words.end(), paint.texels.begin(), paint.texels.end());
}

}  // namespace

std::vector<uint32_t> texelWords(const AssetDisplacement* displacement, const std::vector<const AssetMorphTarget*>& morphs,
                                 const AssetHeatMaps* heat, const AssetPaint* paint) {
  std::vector<uint32_t> words(CUBIST_TEXEL_SETS, CUBIST_NO_SET);
  if (paint) {
    words[CUBIST_TEXEL_SET_PAINT] = static_cast<uint32_t>(words.size());
    appendPaint(words, *paint);
  }
  if (!displacement) return words;
  words[CUBIST_TEXEL_SET_DISPLACEMENT] = static_cast<uint32_t>(words.size());
  appendSet(words, displacement->displacement);
  for (std::size_t t = 0; t < morphs.size(); ++t) {
    words[CUBIST_TEXEL_SET_MORPH + t] = static_cast<uint32_t>(words.size());
    appendSet(words, morphs[t]->displacement);
    if (morphs[t]->weights) {
      words[CUBIST_TEXEL_SET_MORPH_WEIGHTS + t] = static_cast<uint32_t>(words.size());
      appendSet(words, *morphs[t]->weights);
    }
  }
  if (heat)
    for (std::size_t m = 0; m < kHeatMeasures; ++m) {
      words[CUBIST_TEXEL_SET_HEAT + m] = static_cast<uint32_t>(words.size());
      appendSet(words, heat->sets[m]);
    }
  return words;
}

MorphSelection selectMorphTargets(const Asset& asset, const std::vector<runtime::MorphWeight>& morph,
                                  const std::string& source) {
  MorphSelection selection;
  if (morph.empty()) return selection;
  if (morph.size() > CUBIST_MAX_MORPH_TARGETS)
    throw InputError("--morph: at most " + std::to_string(CUBIST_MAX_MORPH_TARGETS) +
                     " morph targets can be blended at once, " + std::to_string(morph.size()) +
                     " were given");
  std::string names;
  for (const AssetMorphTarget& target : asset.morphTargets) names += (names.empty() ? "" : ", ") + target.name;
  for (std::size_t i = 0; i < morph.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (morph[k].name == morph[i].name)
        throw InputError("--morph " + morph[i].name + ": the target is given twice; give each once");
  for (std::size_t i = 0; i < morph.size(); ++i) {
    const auto found = std::find_if(asset.morphTargets.begin(), asset.morphTargets.end(),
                                    [&](const AssetMorphTarget& t) { return t.name == morph[i].name; });
    if (found == asset.morphTargets.end())
      throw InputError(source + ": has no morph target '" + morph[i].name + "'" +
                       (names.empty() ? std::string("; it has none (bake it with a second --mesh)")
                                      : "; it has: " + names));
    selection.targets.push_back(&*found);
    selection.weights[static_cast<int>(i)] = morph[i].weight;
  }
  return selection;
}

DisplacementTextures uploadDisplacement(const Device& device, const std::optional<AssetDisplacement>& displacement,
                                        const std::vector<const AssetMorphTarget*>& morphs,
                                        const AssetHeatMaps* heat, const AssetPaint* paint) {
  CUBIST_ASSERT(morphs.size() <= CUBIST_MAX_MORPH_TARGETS, "at most four morph targets are drawn");
  DisplacementTextures result;
  if (!displacement) {
    result.tiles = storageBuffer(device, {0u});
    result.texels = storageBuffer(device, texelWords(nullptr, {}, nullptr, paint));
    result.hasPaint = paint != nullptr;
    return result;
  }
  result.present = true;
  result.mode = displacement->mode;
  result.tiles = storageBuffer(device, displacement->tiles);
  result.texels = storageBuffer(device, texelWords(&*displacement, morphs, heat, paint));
  result.hasPaint = paint != nullptr;
  result.hasHeatMaps = heat != nullptr;
  result.morphTargets = static_cast<uint32_t>(morphs.size());
  result.hasMorphWeights = std::any_of(morphs.begin(), morphs.end(),
                                       [](const AssetMorphTarget* t) { return t->weights.has_value(); });
  return result;
}

}  // namespace cubist::vk
