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
  QuadMesh mesh;  // R x R quads per base face, in face order; vertices welded
  // Edges used by one quad only after welding: zero exactly when the surface is watertight.
  std::size_t openEdges = 0;
};

// Evaluates every face at u = i / R_m, v = j / R_m (tile level `level`, R_m = R >> level)
// with displacedPosition (displacement_sampling.h) and welds vertices whose float positions
// are identical bit for bit (so a crack leaves two vertices, and open edges).
DenseSurface reconstructDenseSurface(const Asset& asset, const AccPatches& patches, uint32_t level = 0);

// .obj (quads) or .gltf (triangles, buffer embedded as a data URI), by the extension;
// throws InputError for any other extension or a failed write.
void writeDenseSurface(const std::filesystem::path& path, const QuadMesh& mesh);

struct SurfaceDistance {
  double meshToSurface = 0.0;  // relative to M's bounding-box diagonal
  double surfaceToMesh = 0.0;
  double hausdorff = 0.0;      // the larger
};
// M -> surface at M's vertices and triangle centroids; surface -> M at the quads' vertices,
// centres and edge midpoints. Measures the dense surface here and S_n in map_metrics.
SurfaceDistance measureSurfaceDistance(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                       const QuadMesh& dense);
// Those samples: M's i-th (its vertices, then its triangles' centroids: positions + triangles
// of them), and quad q's four (its first corner, its centre and its first two edge midpoints).
glm::dvec3 meshDistanceSample(const TriangleMesh& mesh, std::size_t i);
std::array<glm::dvec3, 4> quadDistanceSamples(const QuadMesh& surface, std::size_t q);

// ACC patches of the asset's base mesh against its exact Catmull-Clark limit (OpenSubdiv,
// adaptive with Gregory end caps) at samples x samples points per face; relative to the base
// limit surface's bounding-box diagonal.
struct AccLimitDistance {
  double max = 0.0;
  double rms = 0.0;
  std::size_t samples = 0;
};
AccLimitDistance measureAccToLimit(const QuadMesh& base, const AccPatches& patches, int samplesPerSide = 9);

}  // namespace cubist
