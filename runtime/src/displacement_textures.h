#pragma once
// The asset's displacement on the device as the asset stores it: the tile geometry words and
// one texel buffer with the displacement's tile set, the drawn morph targets' and their
// weights (patch_interface.h, CUBIST_BINDING_TEXELS), nothing expanded: the shaders decode
// the quantised values themselves (displacement_sampling.h). Without displacement in the
// asset, one-word placeholders keep the descriptor set complete; the shaders never read them.
#include <optional>

#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "cubist/engine/asset.h"
#include "cubist/runtime/view.h"
#include "resources.h"

namespace cubist::vk {

struct DisplacementTextures {
  Buffer tiles;   // one geometry word per base face
  Buffer texels;  // the set-start header, then the sets
  uint32_t morphTargets = 0;
  bool hasMorphWeights = false;  // a drawn target has per-texel weights
  bool hasHeatMaps = false;      // the heat maps' sets are uploaded
  bool hasPaint = false;         // the paint's set is uploaded
  bool present = false;          // the asset has displacement
  DisplacementMode mode = DisplacementMode::Vector;

  VkDeviceSize deviceBytes() const { return tiles.allocated + texels.allocated; }
};

// The texel buffer's words (patch_interface.h, CUBIST_BINDING_TEXELS): the set-start header,
// then the displacement's set and the morph targets' and their weights'.
// With `heat`, its three sets last (CUBIST_TEXEL_SET_HEAT + measure).
// With `paint`, its set (CUBIST_TEXEL_SET_PAINT). Without displacement only the paint's set.
std::vector<uint32_t> texelWords(const AssetDisplacement* displacement, const std::vector<const AssetMorphTarget*>& morphs,
                                 const AssetHeatMaps* heat = nullptr, const AssetPaint* paint = nullptr);

// `morphs`: up to CUBIST_MAX_MORPH_TARGETS targets on the displacement's tiles (asset.h
// checks that), in the order of the weights.
DisplacementTextures uploadDisplacement(const Device& device, const std::optional<AssetDisplacement>& displacement,
                                        const std::vector<const AssetMorphTarget*>& morphs = {},
                                        const AssetHeatMaps* heat = nullptr, const AssetPaint* paint = nullptr);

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
