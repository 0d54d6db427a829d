// The automatic polycube: voxelisation by ray parity, and the mended voxel set as a valid
// polycube of the mesh's genus near the target square count.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cubist/baker/auto_polycube.h"
#include "cubist/baker/mesh_input.h"
#include "generated_meshes.h"

namespace {

using namespace cubist;

TEST(AutoPolycube, VoxelisedTorusHasTheTorusVolume) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 128, 48);
  const SurfaceQuery query(torus);
  const double cell = 0.05;
  const glm::ivec3 dims(60, 20, 60);
  const auto filled = voxelise(query, glm::dvec3(-1.5, -0.5, -1.5), cell, dims);
  std::size_t count = 0;
  for (uint8_t f : filled) count += f;
  const double volume = 2.0 * std::numbers::pi * std::numbers::pi * 1.0 * 0.35 * 0.35;
  EXPECT_NEAR(double(count) * cell * cell * cell, volume, 0.03 * volume);
  // The centre of the ring is empty, the tube's core is filled.
  EXPECT_EQ(filled[(std::size_t(10) * 60 + 30) * 60 + 30], 0);
  EXPECT_EQ(filled[(std::size_t(10) * 60 + 30) * 60 + 50], 1);  // x = 1.025 on the core circle
}

TEST(AutoPolycube, ValidPolycubesOfTheMeshsGenusNearTheTarget) {
  const TriangleMesh torus = test::torusMesh(1.0, 0.35, 96, 32);
  const LoadedMesh holes = loadMesh(std::filesystem::path(CUBIST_CONTENT_DIR) / "meshes" / "3holes.off");
  for (const auto& [mesh, genus] : {std::pair{&torus, 1}, std::pair{&holes.mesh, 3}}) {
    const SurfaceQuery query(*mesh);
    const AutoPolycube result = buildAutomaticPolycube(*mesh, query, genus, {.targetSquares = 300, .maxAttempts = 10});
    const PolycubeSurface surface = buildPolycubeSurface(result.polycube, "automatic");  // throws if invalid
    EXPECT_EQ(surface.genus, genus);
    EXPECT_GT(result.squares, 300u * 4 / 5);
    EXPECT_LT(result.squares, 300u * 5 / 4);
    // The written text is the polycube.
    const Polycube parsed = parsePolycube(result.json, "automatic");
    EXPECT_EQ(parsed.cells, result.polycube.cells);
    EXPECT_EQ(parsed.cellSize, result.polycube.cellSize);
    EXPECT_EQ(parsed.origin, result.polycube.origin);
  }
}

}  // namespace
