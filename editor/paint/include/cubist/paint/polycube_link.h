#pragma once
// P's point of every base vertex, from the polycube an asset was baked from (chunk PCUB).
#include <filesystem>

#include "cubist/engine/asset.h"

namespace cubist::paint {

// Builds the polycube's surface with its base split and adds its points and cells to the asset.
// Throws InputError naming both files when the surface's quads are not the asset's base quads
// (another polycube, or another simplification of an automatic one).
void attachPolycube(Asset& asset, const std::filesystem::path& polycubeJson, const std::string& assetName);

}  // namespace cubist::paint
