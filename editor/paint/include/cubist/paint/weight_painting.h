#pragma once
// The brush on a morph target's per-texel weights (chunk MWGT, docs/design/painting.md): the
// same stamps as the colour, on the displacement's tiles at every level, so the runtime's
// masked blend (cubistMaskedMorphWeights) follows the strokes.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/engine/asset.h"
#include "cubist/paint/paint_canvas.h"
#include "cubist/paint/paint_surface.h"

namespace cubist::paint {

// Moves every weight texel of morph target `target` whose point on `surface` lies within the
// brush's radius of `centre` towards `weight` by the brush's strength there, on the grid of
// 1/128 the baker uses (0 and 1 exact). A target without weights starts from 1 (the unmasked
// blend). Texels on a face's border are painted whether its cell is hidden or not: they are
// shared bit for bit with the neighbouring faces, and a shared texel painted on one side only
// would open a crack in the morph. Throws InputError for a target out of range or an asset
// without vector displacement. `surface` is evaluated at a resolution that every tile size
// divides (kWeightSurfaceResolution or a multiple), so every tile texel is one of its texel
// points: the same point from every face that shares it, and inside the face's box, so that no
// face holding a painted shared texel is passed over. The undo snapshot is a copy of the
// target's weights (a 1-channel set, the size of one displacement channel).
inline constexpr uint32_t kWeightSurfaceResolution = displacement_sampling::kCubistTileMaxResolution;
StampResult stampMorphWeights(Asset& asset, uint32_t target, const PaintSurface& surface, const glm::vec3& centre,
                              const BrushSettings& brush, float weight, const std::vector<bool>& hidden = {});

}  // namespace cubist::paint
