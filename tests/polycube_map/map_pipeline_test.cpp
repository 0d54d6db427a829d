// The polycube map end to end on the sample bunny: segmentation, patch maps, smoothing and
// metrics against stated thresholds (a regression guard: they are what this implementation
// reaches today, not yet the paper's numbers).
#include <gtest/gtest.h>

#include "cubist/baker/map_pipeline.h"
#include "cubist/baker/mesh_input.h"
#include "cubist/baker/surface_query.h"

namespace {

const std::filesystem::path kContent = CUBIST_CONTENT_DIR;

struct Inputs {
  cubist::LoadedMesh mesh;
  cubist::Polycube polycube;
  cubist::PolycubeSurface surface;
  cubist::SnappedStrokes strokes;
};

Inputs loadSample(bool withStrokes) {
  Inputs in;
  in.mesh = cubist::loadMesh(kContent / "meshes" / "bunny-small.off");
  in.polycube = cubist::readPolycube(kContent / "bunny-small.polycube.json");
  in.surface = cubist::buildPolycubeSurface(in.polycube, "bunny-small.polycube.json");
  const cubist::StrokeFile file =
      withStrokes ? cubist::readStrokes(kContent / "bunny-small.strokes.json") : cubist::StrokeFile{};
  in.strokes = cubist::snapStrokes(file, in.mesh.mesh, cubist::triangulate(in.surface.mesh));
  return in;
}

TEST(PolycubeMap, SampleBunnyMeetsItsThresholds) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 5;  // the level; measured: angle 1.130, area 1.763, Hausdorff 0.0045
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  EXPECT_FALSE(result.defaultCorrespondences);
  EXPECT_EQ(result.patchMaps.flippedMeshTriangles, 0u);      // every patch map is an embedding
  EXPECT_EQ(result.patchMaps.flippedPolycubeTriangles, 0u);
  EXPECT_GT(result.patchMaps.patches, 10u);
  EXPECT_EQ(result.metrics.flippedElements, 0u);
  EXPECT_LT(result.metrics.angleDistortion, 1.15);
  EXPECT_LT(result.metrics.areaDistortion, 1.80);
  EXPECT_LT(result.metrics.hausdorff, 0.006);
  EXPECT_GE(result.metrics.angleDistortion, 1.0);  // 1 is an isometry: nothing scores lower
  EXPECT_GE(result.metrics.areaDistortion, 1.0);
  // Smoothing lowers the angle distortion of the composed patch maps.
  EXPECT_LT(result.smoothing.angleAfter, result.smoothing.angleBefore);
  // Every grid vertex lies on M.
  const cubist::SurfaceQuery onMesh(in.strokes.mesh);
  const double diagonal = cubist::boundingBox(in.mesh.mesh.positions).diagonal();
  for (std::size_t v = 0; v < result.map.position.size(); v += 97)
    EXPECT_LT(onMesh.closestPoint(result.map.position[v])->distance, 1e-9 * diagonal);
}

TEST(PolycubeMap, OptimisationLowersItsEnergy) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 3;
  options.optimize = true;
  options.optimization.maxSweeps = 5;
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  EXPECT_GT(result.optimization.sweeps, 0);
  EXPECT_LT(result.optimization.energyAfter, result.optimization.energyBefore);
}

TEST(PolycubeMap, WithoutStrokesUsesTheLatticeCorrespondences) {
  const Inputs in = loadSample(false);
  cubist::PolycubeMapOptions options;
  options.levels = 2;
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  EXPECT_TRUE(result.defaultCorrespondences);
  EXPECT_GT(result.segmentation.pointSamplesKept, 50u);
  EXPECT_EQ(result.patchMaps.flippedMeshTriangles, 0u);
}

}  // namespace
