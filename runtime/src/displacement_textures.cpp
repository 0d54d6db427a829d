#include "displacement_textures.h"

#include <algorithm>
#include <cstring>

#include "cubist/shaders/patch_interface.h"

#include "cubist/engine/error.h"

namespace cubist::vk {
namespace {

constexpr uint16_t kHalfOne = 0x3c00;

// `levels[m]` holds layers * (size >> m)^2 * channels halves, 1 or 3 channels; uploaded as
// R16F or RGBA16F (alpha 1).
SampledArray uploadArray(const Device& device, uint32_t size, uint32_t layers, uint32_t channels,
                         const std::vector<std::vector<uint16_t>>& levels) {
  CUBIST_ASSERT(channels == 1 || channels == 3, "texture arrays have 1 or 3 channels");
  const VkFormat format = channels == 1 ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
  const uint32_t texelChannels = channels == 1 ? 1 : 4;
  const uint32_t levelCount = static_cast<uint32_t>(levels.size());

  VkImageCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {size, size, 1};
  info.mipLevels = levelCount;
  info.arrayLayers = layers;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage image = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateImage, device.get(), &info, nullptr, &image);
  SampledArray result;
  result.image = UniqueImage(device.get(), image);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device.get(), image, &req);
  result.memory = allocateMemory(device, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  result.allocated = req.size;
  CUBIST_VK(vkBindImageMemory, device.get(), image, result.memory.get(), 0);

  // Every level into one staging buffer, widened to the upload format.
  std::vector<VkBufferImageCopy> regions;
  std::vector<uint16_t> staged;
  for (uint32_t m = 0; m < levelCount; ++m) {
    const std::size_t texels = std::size_t{layers} * (size >> m) * (size >> m);
    CUBIST_ASSERT(levels[m].size() == texels * channels, "texture level size matches its extent");
    VkBufferImageCopy region{};
    region.bufferOffset = staged.size() * sizeof(uint16_t);
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, m, 0, layers};
    region.imageExtent = {size >> m, size >> m, 1};
    regions.push_back(region);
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
  const VkDeviceSize bytes = staged.size() * sizeof(uint16_t);
  Buffer staging = createBuffer(device, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  void* mapped = nullptr;
  CUBIST_VK(vkMapMemory, device.get(), staging.memory.get(), 0, bytes, 0, &mapped);
  std::memcpy(mapped, staged.data(), bytes);
  vkUnmapMemory(device.get(), staging.memory.get());

  device.submitAndWait([&](VkCommandBuffer cmd) {
    VkImageMemoryBarrier toTransfer{};
    toTransfer.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
    toTransfer.srcAccessMask = 0;
    toTransfer.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    toTransfer.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    toTransfer.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    toTransfer.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    toTransfer.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    toTransfer.image = image;
    toTransfer.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levelCount, 0, layers};
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &toTransfer);
    vkCmdCopyBufferToImage(cmd, staging.buffer.get(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           static_cast<uint32_t>(regions.size()), regions.data());
    VkImageMemoryBarrier toShader = toTransfer;
    toShader.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    toShader.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    toShader.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    toShader.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_TESSELLATION_EVALUATION_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
                         0, 0, nullptr, 0, nullptr, 1, &toShader);
  });

  VkImageViewCreateInfo viewInfo{};
  viewInfo.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  viewInfo.image = image;
  viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
  viewInfo.format = format;
  viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levelCount, 0, layers};
  VkImageView view = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateImageView, device.get(), &viewInfo, nullptr, &view);
  result.view = UniqueImageView(device.get(), view);
  return result;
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
  if (displacement) {
    result.present = true;
    result.mode = displacement->mode;
    const AssetTextureArray& d = displacement->displacement;
    const AssetTextureArray& n = displacement->normals;
    result.displacement = uploadArray(device, d.layerSize, d.layers, d.channels, d.levels);
    result.normals = uploadArray(device, n.layerSize, n.layers, n.channels, n.levels);
    result.tiles = createDeviceBuffer(device, std::as_bytes(std::span<const DisplacementTile>(displacement->tiles)),
                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!morphs.empty()) {
      // The targets' layers back to back: level m of the whole array is every target's level
      // m in turn (each is layer by layer); their weights the same way, 1 (half 0x3c00) for a
      // target without any, when one of them has weights.
      const bool weighted = std::any_of(morphs.begin(), morphs.end(),
                                        [](const AssetMorphTarget* t) { return t->weights.has_value(); });
      std::vector<std::vector<uint16_t>> levels(d.levels.size()), weightLevels(weighted ? d.levels.size() : 0);
      for (const AssetMorphTarget* morph : morphs) {
        const AssetTextureArray& b = morph->displacement;
        CUBIST_ASSERT(b.layerSize == d.layerSize && b.layers == d.layers && b.channels == 3,
                      "morph targets have the displacement's layout");
        for (std::size_t m = 0; m < levels.size(); ++m) levels[m].insert(levels[m].end(), b.levels[m].begin(), b.levels[m].end());
        for (std::size_t m = 0; m < weightLevels.size(); ++m) {
          if (morph->weights) {
            CUBIST_ASSERT(morph->weights->layerSize == d.layerSize && morph->weights->layers == d.layers &&
                              morph->weights->channels == 1,
                          "morph weights have the displacement's layout");
            weightLevels[m].insert(weightLevels[m].end(), morph->weights->levels[m].begin(), morph->weights->levels[m].end());
          } else {
            weightLevels[m].resize(weightLevels[m].size() + std::size_t(d.layers) * (d.layerSize >> m) * (d.layerSize >> m),
                                   uint16_t{0x3c00});
          }
        }
      }
      const uint32_t layers = d.layers * static_cast<uint32_t>(morphs.size());
      result.morph = uploadArray(device, d.layerSize, layers, 3, levels);
      result.morphTargets = static_cast<uint32_t>(morphs.size());
      if (weighted) {
        result.morphWeights = uploadArray(device, d.layerSize, layers, 1, weightLevels);
        result.hasMorphWeights = true;
      }
    }
  } else {
    const std::vector<std::vector<uint16_t>> zero = {{0, 0, 0}};
    result.displacement = uploadArray(device, 1, 1, 3, zero);
    result.normals = uploadArray(device, 1, 1, 3, zero);
    const DisplacementTile none{};
    result.tiles = createDeviceBuffer(device, std::as_bytes(std::span<const DisplacementTile>(&none, 1)),
                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  }

  if (result.morphTargets == 0) result.morph = uploadArray(device, 1, 1, 3, {{0, 0, 0}});
  if (!result.hasMorphWeights) result.morphWeights = uploadArray(device, 1, 1, 1, {{0x3c00}});

  VkSamplerCreateInfo samplerInfo{};
  samplerInfo.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
  samplerInfo.magFilter = VK_FILTER_NEAREST;
  samplerInfo.minFilter = VK_FILTER_NEAREST;
  samplerInfo.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  samplerInfo.addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateSampler, device.get(), &samplerInfo, nullptr, &sampler);
  result.sampler = UniqueSampler(device.get(), sampler);
  return result;
}

}  // namespace cubist::vk
