#pragma once
// --export-textures: the bake's displacement tiles, at full precision, as EXR.
#include <filesystem>

#include "cubist/baker/displacement/displacement.h"

namespace cubist {

// Writes displacement.exr into `directory` (created if missing): every face's level-0 tile at
// the baked resolution (before the per-face coarsening and the quantisation), float, laid out
// face by face in rows of a square grid (attributes cubist:tile_size, cubist:faces). Throws
// InputError on failure.
void writeTextureArrays(const std::filesystem::path& directory, const FaceTiles& tiles);

}  // namespace cubist
