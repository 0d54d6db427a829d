#pragma once
// The asset's displacement and normal texture arrays on the device: half-float 2D arrays with
// their full mip chains (RGB data goes up as RGBA16F, which every device can sample), a
// NEAREST sampler (displacement_sampling.h blends four texelFetch taps itself), and the
// per-face tile records as a storage buffer. Without displacement in the asset, 1x1
// placeholders keep the descriptor set complete; the shaders then never read them.
#include <optional>

#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "cubist/engine/asset.h"
#include "cubist/runtime/view.h"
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
  // The selected morph targets' arrays, target t in layers [t L, (t + 1) L); a 1x1
  // placeholder without targets.
  SampledArray morph;
  uint32_t morphTargets = 0;
  // Their per-texel weights (R16F) in the same layers, 1 for a target without any; a 1x1
  // placeholder when none of them has weights (hasMorphWeights false).
  SampledArray morphWeights;
  bool hasMorphWeights = false;
  bool present = false;  // the asset has displacement
  DisplacementMode mode = DisplacementMode::Vector;

  VkDeviceSize deviceBytes() const {
    return displacement.allocated + normals.allocated + tiles.allocated + morph.allocated + morphWeights.allocated;
  }
};

// `morphs`: up to CUBIST_MAX_MORPH_TARGETS targets in the displacement's layout (asset.h
// checks that), in the order of the weights.
DisplacementTextures uploadDisplacement(const Device& device, const std::optional<AssetDisplacement>& displacement,
                                        const std::vector<const AssetMorphTarget*>& morphs = {});

// The morph targets and weights that --morph NAME=W asks for, resolved against the asset.
struct MorphSelection {
  std::vector<const AssetMorphTarget*> targets;  // into the asset, in the order given
  glm::vec4 weights{0.0f};
};
// Throws InputError (one line, naming `source`) for more than CUBIST_MAX_MORPH_TARGETS
// entries, a name the asset does not have (listing those it has), a name given twice, or
// targets without vector displacement.
MorphSelection selectMorphTargets(const Asset& asset, const std::vector<runtime::MorphWeight>& morph,
                                  const std::string& source);

}  // namespace cubist::vk
