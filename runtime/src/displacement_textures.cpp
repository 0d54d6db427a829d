#include "displacement_textures.h"

#include <algorithm>
#include <utility>

#include "cubist/shaders/patch_interface.h"

#include "cubist/engine/error.h"

namespace cubist::vk {
namespace {

constexpr uint16_t kHalfOne = 0x3c00;

// Every level of a texture array in one staging block, widened to the upload format, with
// the copy region of each level.
struct StagedLevels {
  std::vector<uint16_t> halves;
  std::vector<VkBufferImageCopy> regions;
};

StagedLevels stageLevels(uint32_t size, uint32_t layers, uint32_t channels,
                         const std::vector<std::vector<uint16_t>>& levels) {
  const uint32_t texelChannels = channels == 1 ? 1 : 4;
  StagedLevels result;
  std::vector<uint16_t>& staged = result.halves;
  for (uint32_t m = 0; m < static_cast<uint32_t>(levels.size()); ++m) {
    const std::size_t texels = std::size_t{layers} * (size >> m) * (size >> m);
    CUBIST_ASSERT(levels[m].size() == texels * channels, "texture level size matches its extent");
    VkBufferImageCopy region{};
    region.bufferOffset = staged.size() * sizeof(uint16_t);
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, m, 0, layers};
    region.imageExtent = {size >> m, size >> m, 1};
    result.regions.push_back(region);
    if (channels == 1) {
      staged.insert(staged.end(), levels[m].begin(), levels[m].end());
    } else {
      for (std::size_t t = 0; t < texels; ++t) {
        staged.insert(staged.end(), levels[m].begin() + static_cast<std::ptrdiff_t>(3 * t),
                      levels[m].begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
        staged.push_back(kHalfOne);
      }
    }
    // Keep the next region's offset a multiple of the texel size (and of 4).
    while ((staged.size() * sizeof(uint16_t)) % (4 * texelChannels * sizeof(uint16_t)) != 0) staged.push_back(0);
  }
  return result;
}

// One image layout transition of the whole `range`, between the given accesses and stages.
struct LayoutTransition {
  VkAccessFlags srcAccess = 0;
  VkAccessFlags dstAccess = 0;
  VkImageLayout oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout newLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags srcStage = 0;
  VkPipelineStageFlags dstStage = 0;
};

void transitionImage(VkCommandBuffer cmd, VkImage image, const VkImageSubresourceRange& range,
                     const LayoutTransition& transition) {
  VkImageMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
  barrier.srcAccessMask = transition.srcAccess;
  barrier.dstAccessMask = transition.dstAccess;
  barrier.oldLayout = transition.oldLayout;
  barrier.newLayout = transition.newLayout;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image;
  barrier.subresourceRange = range;
  vkCmdPipelineBarrier(cmd, transition.srcStage, transition.dstStage, 0, 0, nullptr, 0, nullptr, 1, &barrier);
}

// Copies the staged levels into `image` and leaves it ready for the shaders that sample it.
void recordUpload(VkCommandBuffer cmd, VkBuffer staging, VkImage image, const std::vector<VkBufferImageCopy>& regions,
                  const VkImageSubresourceRange& range) {
  transitionImage(cmd, image, range,
                  {0, VK_ACCESS_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT});
  vkCmdCopyBufferToImage(cmd, staging, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         static_cast<uint32_t>(regions.size()), regions.data());
  transitionImage(cmd, image, range,
                  {VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_PIPELINE_STAGE_TESSELLATION_EVALUATION_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT});
}

// `levels[m]` holds layers * (size >> m)^2 * channels halves, 1 or 3 channels; uploaded as
// R16F or RGBA16F (alpha 1).
SampledArray uploadArray(const Device& device, uint32_t size, uint32_t layers, uint32_t channels,
                         const std::vector<std::vector<uint16_t>>& levels) {
  CUBIST_ASSERT(channels == 1 || channels == 3, "texture arrays have 1 or 3 channels");
  const VkFormat format = channels == 1 ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
  const uint32_t levelCount = static_cast<uint32_t>(levels.size());

  DeviceImage created = createDeviceImage(
      device, {format, {size, size}, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, levelCount, layers});
  SampledArray result;
  result.image = std::move(created.image);
  result.memory = std::move(created.memory);
  result.allocated = created.allocated;
  const VkImage image = result.image.get();

  const StagedLevels staged = stageLevels(size, layers, channels, levels);
  Buffer staging = createStagingBuffer(device, std::as_bytes(std::span<const uint16_t>(staged.halves)));
  const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, levelCount, 0, layers};
  device.submitAndWait(
      [&](VkCommandBuffer cmd) { recordUpload(cmd, staging.buffer.get(), image, staged.regions, range); });

  result.view = createImageView(device.get(), image, format, VK_IMAGE_ASPECT_COLOR_BIT,
                                VK_IMAGE_VIEW_TYPE_2D_ARRAY, levelCount, layers);
  return result;
}

// The targets' layers back to back: level m of the whole array is every target's level m in
// turn (each is layer by layer).
std::vector<std::vector<uint16_t>> concatMorphLevels(const AssetTextureArray& d,
                                                     const std::vector<const AssetMorphTarget*>& morphs) {
  std::vector<std::vector<uint16_t>> levels(d.levels.size());
  for (const AssetMorphTarget* morph : morphs) {
    const AssetTextureArray& b = morph->displacement;
    CUBIST_ASSERT(b.layerSize == d.layerSize && b.layers == d.layers && b.channels == 3,
                  "morph targets have the displacement's layout");
    for (std::size_t m = 0; m < levels.size(); ++m) levels[m].insert(levels[m].end(), b.levels[m].begin(), b.levels[m].end());
  }
  return levels;
}

// Their weights the same way, 1 (half 0x3c00) for a target without any.
std::vector<std::vector<uint16_t>> concatMorphWeightLevels(const AssetTextureArray& d,
                                                           const std::vector<const AssetMorphTarget*>& morphs) {
  std::vector<std::vector<uint16_t>> weightLevels(d.levels.size());
  for (const AssetMorphTarget* morph : morphs) {
    for (std::size_t m = 0; m < weightLevels.size(); ++m) {
      if (morph->weights) {
        CUBIST_ASSERT(morph->weights->layerSize == d.layerSize && morph->weights->layers == d.layers &&
                          morph->weights->channels == 1,
                      "morph weights have the displacement's layout");
        weightLevels[m].insert(weightLevels[m].end(), morph->weights->levels[m].begin(), morph->weights->levels[m].end());
      } else {
        weightLevels[m].resize(weightLevels[m].size() + std::size_t(d.layers) * (d.layerSize >> m) * (d.layerSize >> m),
                               kHalfOne);
      }
    }
  }
  return weightLevels;
}

// The morph targets' arrays, and their weights when one of them has weights.
void uploadMorphTargets(DisplacementTextures& result, const Device& device, const AssetTextureArray& d,
                        const std::vector<const AssetMorphTarget*>& morphs) {
  const bool weighted = std::any_of(morphs.begin(), morphs.end(),
                                    [](const AssetMorphTarget* t) { return t->weights.has_value(); });
  const uint32_t layers = d.layers * static_cast<uint32_t>(morphs.size());
  result.morph = uploadArray(device, d.layerSize, layers, 3, concatMorphLevels(d, morphs));
  result.morphTargets = static_cast<uint32_t>(morphs.size());
  if (weighted) {
    result.morphWeights = uploadArray(device, d.layerSize, layers, 1, concatMorphWeightLevels(d, morphs));
    result.hasMorphWeights = true;
  }
}

void uploadAssetDisplacement(DisplacementTextures& result, const Device& device, const AssetDisplacement& displacement,
                             const std::vector<const AssetMorphTarget*>& morphs) {
  result.present = true;
  result.mode = displacement.mode;
  const AssetTextureArray& d = displacement.displacement;
  const AssetTextureArray& n = displacement.normals;
  result.displacement = uploadArray(device, d.layerSize, d.layers, d.channels, d.levels);
  result.normals = uploadArray(device, n.layerSize, n.layers, n.channels, n.levels);
  result.tiles = createDeviceBuffer(device, std::as_bytes(std::span<const DisplacementTile>(displacement.tiles)),
                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  if (!morphs.empty()) uploadMorphTargets(result, device, d, morphs);
}

// 1x1 zero arrays and one empty tile, for an asset without displacement.
void uploadDisplacementPlaceholders(DisplacementTextures& result, const Device& device) {
  const std::vector<std::vector<uint16_t>> zero = {{0, 0, 0}};
  result.displacement = uploadArray(device, 1, 1, 3, zero);
  result.normals = uploadArray(device, 1, 1, 3, zero);
  const DisplacementTile none{};
  result.tiles = createDeviceBuffer(device, std::as_bytes(std::span<const DisplacementTile>(&none, 1)),
                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

// NEAREST everywhere, clamped to the edge, every mip level reachable.
UniqueSampler createNearestSampler(VkDevice device) {
  VkSamplerCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
  info.magFilter = info.minFilter = VK_FILTER_NEAREST;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateSampler, device, &info, nullptr, &sampler);
  return UniqueSampler(device, sampler);
}

}  // namespace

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
                                        const std::vector<const AssetMorphTarget*>& morphs) {
  CUBIST_ASSERT(morphs.size() <= CUBIST_MAX_MORPH_TARGETS, "at most four morph targets are drawn");
  DisplacementTextures result;
  if (displacement)
    uploadAssetDisplacement(result, device, *displacement, morphs);
  else
    uploadDisplacementPlaceholders(result, device);

  if (result.morphTargets == 0) result.morph = uploadArray(device, 1, 1, 3, {{0, 0, 0}});
  if (!result.hasMorphWeights) result.morphWeights = uploadArray(device, 1, 1, 1, {{kHalfOne}});
  result.sampler = createNearestSampler(device.get());
  return result;
}

}  // namespace cubist::vk
