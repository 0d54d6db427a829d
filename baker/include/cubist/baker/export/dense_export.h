#pragma once
// The reconstructed dense surface (ACC of the base mesh + displacement at the tile
// resolution), as one welded mesh, and what it is measured by.
#include <array>
#include <cstddef>
#include <filesystem>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

struct DenseSurface {
  QuadMesh mesh;  // r x r quads per base face, in face order; vertices welded
  // Edges used by one quad only after welding: zero exactly when the surface is watertight.
  std::size_t openEdges = 0;
  uint32_t resolution = 0;  // r
  // Per face, its (r + 1)^2 points (row j, point i) as mesh vertices: a FaceTiles layout.
  std::vector<uint32_t> texelVertex;
};

// Evaluates every face at u = i / r, v = j / r, i, j = 0..r (r = `resolution`, a power of two;
// 0: the largest tile size) with displacedPosition at density r (displacement_sampling.h), so
// faces of any tile size give r x r quads, and welds vertices whose float positions are
// identical bit for bit (so a crack leaves two vertices, and open edges).
DenseSurface reconstructDenseSurface(const Asset& asset, const AccPatches& patches, uint32_t resolution = 0);

// .obj (quads) or .gltf (triangles, buffer embedded as a data URI), by the extension;
// throws InputError for any other extension or a failed write.
void writeDenseSurface(const std::filesystem::path& path, const QuadMesh& mesh);

}  // namespace cubist
