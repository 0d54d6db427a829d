#pragma once
// --export-textures: the asset's texture arrays as EXR files.
#include <filesystem>

#include "cubist/engine/asset.h"

namespace cubist {

// Writes displacement.exr and normals.exr into `directory` (created if missing): one
// subimage per layer, each with all mip levels, half floats. Throws InputError on failure.
void writeTextureArrays(const std::filesystem::path& directory, const AssetDisplacement& displacement);

}  // namespace cubist
