// asset-info ASSET.cubist...: what a game engine does with a baked asset, on the CPU. Reads
// it (every size and checksum checked), builds the ACC patches of its base mesh, and
// evaluates one face's patch, plain and displaced, where a tessellator would.
#include <cstdio>
#include <exception>

#include <cubist/engine/acc_patches.h>
#include <cubist/engine/asset.h>
#include <cubist/engine/displacement_sampling.h>
#include <cubist/engine/error.h>
#include <cubist/engine/mesh.h>
#include <cubist/engine/version.h>

namespace {

void describe(const char* path) {
  const cubist::Asset asset = cubist::readAsset(path);
  cubist::QuadMesh base;
  base.positions.assign(asset.base.positions.begin(), asset.base.positions.end());
  base.quads = asset.base.quads;
  const cubist::AccPatches patches = cubist::buildAccPatches(base);
  std::printf("%s: %zu faces, %zu vertices, %zu morph targets\n", path, asset.base.quads.size(),
              asset.base.positions.size(), asset.morphTargets.size());
  // The middle of face 0, as a tessellation evaluation shader would place it.
  const uint32_t face = 0;
  const float u = 0.5f, v = 0.5f;
  const cubist::AccSample limit = cubist::evaluate(patches, face, u, v);
  std::printf("  face %u at (%.1f, %.1f): limit surface (%.6f, %.6f, %.6f), normal (%.4f, %.4f, %.4f)\n", face,
              double(u), double(v), double(limit.position.x), double(limit.position.y), double(limit.position.z),
              double(limit.normal.x), double(limit.normal.y), double(limit.normal.z));
  if (asset.displacement) {
    // Read at the tile's full resolution: the density of a tessellation as fine as the tile.
    const float density = float(asset.displacement->tile(face).size);
    const glm::vec3 p = cubist::displacedPosition(asset, patches, face, u, v, density);
    std::printf("  displaced (%.6f, %.6f, %.6f)\n", double(p.x), double(p.y), double(p.z));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: asset-info ASSET.cubist... (Cubist %s)\n", cubist::kCubistVersion);
    return 2;
  }
  for (int i = 1; i < argc; ++i) {
    try {
      describe(argv[i]);
    } catch (const std::exception& error) {  // InputError: a damaged or older asset, named
      std::fprintf(stderr, "asset-info: error: %s\n", error.what());
      return 1;
    }
  }
  return 0;
}
