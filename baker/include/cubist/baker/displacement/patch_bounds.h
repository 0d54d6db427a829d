#pragma once
// Per-face bounds for culling ACC patches before tessellation (the runtime's control stage;
// docs/design/runtime.md, "Culling"): the box of the face's displacement vectors, and a cone
// around the normals of the triangles the runtime can draw for the face, bare and displaced.
//
// The box is exact: every drawn displacement is a bilinear blend of stored texels, so it lies
// in the box of the face's decoded texels over all its levels. The cones are measured: the
// normals of the triangles (both diagonals of every cell) of the uniform tessellations of
// 1..8 segments a side and more sparsely up to twice the tile's resolution, each at its own
// density so that it samples the tile level the runtime samples there, plus the displaced
// surface's own normals on the finest; then widened by a margin for the tessellator's
// triangles that lie between those grids (fractional spacing, rings that join an edge's
// level to the inner one). The culling test with those cones is checked by rendering with
// culling on and off from many cameras.
#include <cstdint>
#include <vector>

#include "cubist/engine/asset.h"

namespace cubist {

struct AccPatches;

struct PatchBoundsOptions {
  // Cells per side of the grid on the bare ACC surface.
  uint32_t bareCells = 16;
  // Added to each cone's half angle (degrees), for triangles between the sampled grids. With
  // no margin at all the images of the content samples were still identical with culling on
  // and off from every camera tried; a cone whose half angle reaches 90 degrees is stored as
  // none.
  float marginDegrees = 5.0f;
  // Cap on the segments a side of the displaced surface's finest sampled tessellation.
  uint32_t maxDisplacedCells = 64;
};

// One bound per base quad of `asset` (its displacement, if any, included), for `patches`
// built from asset.base with buildAccPatches.
std::vector<AssetPatchBounds> computePatchBounds(const Asset& asset, const AccPatches& patches,
                                                 const PatchBoundsOptions& options = {});

// A cone (unit axis, sine of the half angle widened by `marginRadians`; sine 2 for none)
// around unit vectors: the normalized mean, improved by steps towards the farthest vector.
glm::vec4 boundingCone(const std::vector<glm::vec3>& unitVectors, float marginRadians);

}  // namespace cubist
