#pragma once
// The asset's displacement and normal texture arrays on the device: half-float 2D arrays with
// their full mip chains (RGB data goes up as RGBA16F, which every device can sample), a
// NEAREST sampler (displacement_sampling.h blends four texelFetch taps itself), and the
// per-face tile records as a storage buffer. Without displacement in the asset, 1x1
// placeholders keep the descriptor set complete; the shaders then never read them.
#include <optional>

#include "cubist/engine/asset.h"
#include "resources.h"

namespace cubist::vk {

struct SampledArray {
  UniqueImage image;
  UniqueMemory memory;
  UniqueImageView view;
  VkDeviceSize allocated = 0;
};

struct DisplacementTextures {
  SampledArray displacement;
  SampledArray normals;
  UniqueSampler sampler;
  Buffer tiles;
  bool present = false;  // the asset has displacement
  DisplacementMode mode = DisplacementMode::Vector;

  VkDeviceSize deviceBytes() const { return displacement.allocated + normals.allocated + tiles.allocated; }
};

DisplacementTextures uploadDisplacement(const Device& device, const std::optional<AssetDisplacement>& displacement);

}  // namespace cubist::vk
