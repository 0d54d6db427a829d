// The polycube map end to end on the sample bunny: segmentation, patch maps, smoothing and
// metrics against stated thresholds (a regression guard: they are what this implementation
// reaches today, not yet the paper's numbers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <string>

#include <glm/geometric.hpp>

#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/pipeline/map_pipeline.h"
#include "cubist/baker/map/unfolded_flips.h"
#include "cubist/baker/map/multires.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/strokes/tunnel_loops.h"

namespace {

const std::filesystem::path kContent = CUBIST_CONTENT_DIR;

void printMetrics(const std::string& what, const cubist::MapMetrics& m) {
  std::printf("%s: angle %.4f area %.4f flipped %zu hausdorff %.5f\n", what.c_str(), m.angleDistortion, m.areaDistortion,
              m.flippedElements, m.hausdorff);
}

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
  printMetrics("bunny-small", result.metrics);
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

TEST(PolycubeMap, RelaxedSampleBunnyMeetsItsThresholds) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 5;
  options.relax = true;  // measured: angle 1.069, area 1.099, 0 flipped, Hausdorff 0.0040 (paper's Bunny: 1.01 / 1.13 / 0.0072)
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  printMetrics("bunny-small relaxed", result.metrics);
  EXPECT_GT(result.relaxation.iterations, 10);
  EXPECT_LT(result.relaxation.energyAfter, 0.5 * result.relaxation.energyBefore);
  EXPECT_EQ(result.relaxation.pinned, result.samples);
  EXPECT_EQ(result.metrics.flippedElements, 0u);
  EXPECT_LT(result.metrics.angleDistortion, 1.09);
  EXPECT_LT(result.metrics.areaDistortion, 1.13);
  EXPECT_LT(result.metrics.hausdorff, 0.005);
}

// Without the coverage springs the relaxation pulls the grid back from the ears' tips.
TEST(PolycubeMap, RelaxationCoverageSpringsKeepTheGridOnThinParts) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 5;
  options.relax = true;
  options.relaxation.coverageStiffness = 0.0;
  options.capture = false;  // which would bring the grid back onto the tips after the smoothing
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  printMetrics("bunny-small relaxed without coverage springs", result.metrics);
  // Measured 0.0062, against 0.0040 with them (RelaxedSampleBunnyMeetsItsThresholds).
  EXPECT_GT(result.metrics.hausdorff, 0.0055);
}

TEST(PolycubeMap, StretchMinimisedSampleBunnyTradesAngleForAreaAndDistance) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 5;
  options.discs.stretchIterations = 3;  // measured: angle 1.178, area 1.405, 0 flipped, Hausdorff 0.0041
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  printMetrics("bunny-small stretch-minimised", result.metrics);
  EXPECT_EQ(result.patchMaps.flippedMeshTriangles, 0u);  // the reweighted maps are still embeddings
  EXPECT_EQ(result.patchMaps.flippedPolycubeTriangles, 0u);
  EXPECT_EQ(result.metrics.flippedElements, 0u);
  // Against the mean-value maps' 1.130 / 1.763 / 0.0045 (SampleBunnyMeetsItsThresholds).
  EXPECT_LT(result.metrics.areaDistortion, 1.45);
  EXPECT_LT(result.metrics.hausdorff, 0.0043);
  EXPECT_LT(result.metrics.angleDistortion, 1.20);
}

TEST(PolycubeMap, UntanglingRemovesAFoldAndLeavesTheRestAlone) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 4;
  options.untangle = false;
  auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  const std::size_t ownFlips = result.metrics.flippedElements;  // 2 at this level, near the ear loops
  // And a fold made here: one grid vertex swapped with its neighbour across a quad edge.
  const auto& q = result.grid.domain.quads[result.grid.domain.quads.size() / 2];
  std::swap(result.map.position[q[0]], result.map.position[q[2]]);
  std::swap(result.map.meshTriangle[q[0]], result.map.meshTriangle[q[2]]);
  const cubist::MapSamples folded = result.map;
  const std::size_t flips = cubist::flippedGridTriangles(in.strokes.mesh, result.grid, result.map).size();
  ASSERT_GT(flips, ownFlips);
  // The Laplacian rounds alone (no vertex repair), as the untangling was first built.
  cubist::MapSamples laplacianOnly = folded;
  cubist::UntangleOptions noRepair;
  noRepair.vertexSweeps = 0;
  noRepair.energyRounds = 0;
  const cubist::UntangleResult l = cubist::untangleMap(in.strokes.mesh, result.grid, laplacianOnly, noRepair);
  const cubist::UntangleResult u = cubist::untangleMap(in.strokes.mesh, result.grid, result.map);
  EXPECT_EQ(u.flipsBefore, flips);
  std::printf("own %zu, with the fold %zu, after %zu in %d rounds (%zu by Laplacian rounds alone)\n", ownFlips, flips,
              u.flipsAfter, u.rounds, l.flipsAfter);
  // Measured: 2 own, 5 with the fold; the Laplacian rounds alone leave 1, beside an ear loop's
  // sample; the vertex-by-vertex repair undoes that one too.
  EXPECT_GE(l.flipsAfter, 1u);
  EXPECT_EQ(u.flipsAfter, 0u);
  EXPECT_EQ(cubist::flippedGridTriangles(in.strokes.mesh, result.grid, result.map).size(), u.flipsAfter);
  // Far from the fold nothing moved.
  std::size_t moved = 0;
  for (std::size_t v = 0; v < folded.position.size(); ++v) moved += folded.position[v] != result.map.position[v] ? 1 : 0;
  EXPECT_LT(moved, folded.position.size() / 20);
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

// 3holes (genus 3) from its two control points alone: the tunnel loops become strokes and
// the lattice vertices fill in the rest.
Inputs loadThreeHoles() {
  Inputs in;
  in.mesh = cubist::loadMesh(kContent / "meshes" / "3holes.off");
  in.polycube = cubist::readPolycube(kContent / "3holes.polycube.json");
  in.surface = cubist::buildPolycubeSurface(in.polycube, "3holes.polycube.json");
  cubist::StrokeFile file = cubist::readStrokes(kContent / "3holes.strokes.json");
  const cubist::TriangleMesh polycubeTriangles = cubist::triangulate(in.surface.mesh);
  const auto loops = cubist::addTunnelStrokes(file, in.mesh.mesh, polycubeTriangles, 3, "3holes.strokes.json");
  EXPECT_EQ(loops.size(), 3u);
  in.strokes = cubist::snapStrokes(file, in.mesh.mesh, polycubeTriangles);
  return in;
}

TEST(PolycubeMap, ThreeHolesRelaxedMeetsThePapersHoles3Row) {
  const Inputs in = loadThreeHoles();
  cubist::PolycubeMapOptions options;
  options.levels = 5;
  options.relax = true;  // measured: angle 1.037, area 1.009, 0 flipped, Hausdorff 0.0010
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  printMetrics("3holes relaxed", result.metrics);
  EXPECT_TRUE(result.defaultCorrespondences);  // the tunnel loops are not the artist's strokes
  EXPECT_EQ(result.metrics.flippedElements, 0u);
  EXPECT_LE(result.metrics.angleDistortion, 1.10);  // the paper's Holes 3: 1.10 / 1.18 / 0.0045
  EXPECT_LE(result.metrics.areaDistortion, 1.18);
  EXPECT_LE(result.metrics.hausdorff, 0.0045);
}

TEST(PolycubeMap, ThreeHolesWithTheDefaultsIsFlipFree) {
  const Inputs in = loadThreeHoles();
  cubist::PolycubeMapOptions options;
  options.levels = 5;  // measured: angle 1.153, area 1.062, 0 flipped, Hausdorff 0.0014
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  EXPECT_EQ(result.metrics.flippedElements, 0u);
  EXPECT_LT(result.metrics.angleDistortion, 1.17);  // not the paper's 1.10 without --relax
  EXPECT_LT(result.metrics.areaDistortion, 1.08);
  EXPECT_LT(result.metrics.hausdorff, 0.0025);
}

}  // namespace

namespace {

// An icosphere of radius 1 (5120 triangles), counter-clockwise from outside.
cubist::TriangleMesh unitSphere() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  cubist::TriangleMesh m;
  m.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < 4; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
    std::vector<std::array<uint32_t, 3>> next;
    const auto mid = [&](uint32_t a, uint32_t b) {
      auto [it, inserted] = midpoint.try_emplace(std::minmax(a, b), uint32_t(m.positions.size()));
      if (inserted) m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
      return it->second;
    };
    for (const auto& f : m.triangles) {
      const uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.insert(next.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    m.triangles = std::move(next);
  }
  for (auto& p : m.positions) p = glm::normalize(p);
  return m;
}

// One cube (2 x 2 squares a side) onto the unit sphere, with no strokes.
struct CubeOntoSphere {
  cubist::Polycube cube;
  cubist::PolycubeSurface surface;
  cubist::SnappedStrokes none;
};

CubeOntoSphere cubeOntoSphere() {
  CubeOntoSphere c;
  c.cube.cellSize = 1.2;
  c.cube.origin = glm::dvec3(-0.6);
  c.cube.cells = {{0, 0, 0}};
  c.cube.baseSplit = 2;
  c.surface = cubist::buildPolycubeSurface(c.cube, "cube");
  c.none = cubist::snapStrokes({}, unitSphere(), cubist::triangulate(c.surface.mesh));
  return c;
}

// The cube's S_4 grid vertices by (base face, i, j) on each face's 16 x 16 lattice.
std::map<std::tuple<uint32_t, long, long>, uint32_t> cubeGridVertexAt(const cubist::GridSurface& grid) {
  std::map<std::tuple<uint32_t, long, long>, uint32_t> at;
  for (uint32_t v = 0; v < grid.vertexUv.size(); ++v)
    at.emplace(std::tuple(grid.vertexBaseFace[v], std::lround(16.0 * grid.vertexUv[v].x),
                          std::lround(16.0 * grid.vertexUv[v].y)),
               v);
  return at;
}

// `map` with base face 0's vertices whose i and j lie in [first, last] mirrored across i = 8:
// every grid triangle in that patch turned over.
cubist::MapSamples mirroredPatch(const cubist::GridSurface& grid, const cubist::MapSamples& map, long first, long last) {
  const auto at = cubeGridVertexAt(grid);
  cubist::MapSamples mirrored = map;
  for (const auto& [cell, v] : at) {
    const auto [face, i, j] = cell;
    if (face != 0 || i < first || i > last || j < first || j > last) continue;
    const uint32_t mirror = at.at({face, 16 - i, j});
    mirrored.position[v] = map.position[mirror];
    mirrored.meshTriangle[v] = map.meshTriangle[mirror];
  }
  return mirrored;
}

TEST(PolycubeMap, CubeOntoSphereIsFlipFreeAndNearlyConformal) {
  const auto [cube, surface, none] = cubeOntoSphere();
  cubist::PolycubeMapOptions options;
  options.levels = 4;
  const auto result = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
  EXPECT_EQ(result.metrics.flippedElements, 0u);
  EXPECT_EQ(result.patchMaps.flippedMeshTriangles, 0u);
  printMetrics("cube onto sphere", result.metrics);
  EXPECT_LT(result.metrics.angleDistortion, 1.1);
  EXPECT_LT(result.metrics.hausdorff, 0.01);
}

// The relaxation's conformal blend gives up area for angles: a cube onto a sphere relaxed
// toward a conformal map is nearly free of angle distortion, toward an isometry of area.
TEST(PolycubeMap, ConformalRelaxationTradesAreaForAngles) {
  const auto [cube, surface, none] = cubeOntoSphere();
  const auto relaxed = [&](double conformalBlend) {
    cubist::PolycubeMapOptions options;
    options.levels = 4;
    options.relax = true;
    options.relaxation.conformalBlend = conformalBlend;
    const auto result = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
    printMetrics("cube onto sphere, conformal blend " + std::to_string(conformalBlend), result.metrics);
    EXPECT_EQ(result.metrics.flippedElements, 0u);
    EXPECT_LT(result.metrics.hausdorff, 0.01);
    return result.metrics;
  };
  const auto isometric = relaxed(0.0), conformal = relaxed(1.0);
  EXPECT_LT(conformal.angleDistortion, 1.003);
  EXPECT_LT(conformal.angleDistortion, isometric.angleDistortion - 0.002);
  EXPECT_GT(conformal.areaDistortion, isometric.areaDistortion + 0.01);
}

// A patch of the grid turned over (its inner vertices mirrored across its middle), opened by the
// foldover-free energy alone (no vertex moves, no Laplacian rounds) from the patch's edge
// inwards, without slivers. In the pipeline it takes the folds those leave: the zero-input
// knight's 13 -> 1.
TEST(PolycubeMap, UntanglingOpensATurnedOverPatch) {
  const auto [cube, surface, none] = cubeOntoSphere();
  cubist::PolycubeMapOptions options;
  options.levels = 4;
  auto result = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
  ASSERT_EQ(result.metrics.flippedElements, 0u);
  const auto& grid = result.grid;
  const auto at = cubeGridVertexAt(grid);
  result.map = mirroredPatch(grid, result.map, 5, 11);
  const cubist::MapSamples turned = result.map;
  const std::size_t flips = cubist::flippedGridTriangles(none.mesh, grid, turned).size();
  ASSERT_GT(flips, 20u);
  cubist::UntangleOptions energyOnly;
  energyOnly.maxRounds = 0;     // round 0 only, which has no Laplacian steps
  energyOnly.vertexSweeps = 0;  // and no vertex moves
  cubist::MapSamples without = turned;
  cubist::UntangleOptions nothing = energyOnly;
  nothing.energyRounds = 0;
  EXPECT_EQ(cubist::untangleMap(none.mesh, grid, without, nothing).flipsAfter, flips);
  // More folds than the untangling takes on, or a region larger than the energy's: left as is.
  cubist::UntangleOptions fewFolds = energyOnly, smallRegion = energyOnly;
  fewFolds.maxFolds = flips - 1;
  smallRegion.energyMaxRegion = 10;
  for (const cubist::UntangleOptions* capped : {&fewFolds, &smallRegion}) {
    cubist::MapSamples left = turned;
    const cubist::UntangleResult c = cubist::untangleMap(none.mesh, grid, left, *capped);
    EXPECT_EQ(c.flipsAfter, flips);
    EXPECT_EQ(c.skipped, capped == &fewFolds);
    EXPECT_EQ(c.energySkipped, capped == &smallRegion);
    EXPECT_EQ(left.position, turned.position);
  }
  const cubist::UntangleResult u = cubist::untangleMap(none.mesh, grid, result.map, energyOnly);
  std::printf("turned over: %zu flips, %zu after the energy's %d rounds\n", flips, u.flipsAfter, u.energyRounds);
  EXPECT_EQ(u.flipsAfter, 0u);
  EXPECT_FALSE(u.skipped || u.energySkipped);
  EXPECT_EQ(cubist::flippedGridTriangles(none.mesh, grid, result.map).size(), 0u);
  const double scale = cubist::gridAreaScale(grid, result.map);
  double worst = 0.0;
  for (uint32_t t = 0; t < 2 * grid.domain.quads.size(); ++t)
    worst = std::max(worst, cubist::gridTriangleQuality(none.mesh, grid, result.map, t, scale).angleDistortion);
  EXPECT_LT(worst, 20.0);

  // Held vertices (the capture's) stay where they are; the rest still opens the patch.
  cubist::MapSamples holding = turned;
  std::vector<uint8_t> held(grid.vertexUv.size(), 0);
  const uint32_t centre = at.at({0u, 8l, 8l}), corner = at.at({0u, 5l, 5l});
  held[centre] = held[corner] = 1;
  const cubist::UntangleResult h = cubist::untangleMap(none.mesh, grid, holding, energyOnly, held);
  EXPECT_EQ(holding.position[centre], turned.position[centre]);
  EXPECT_EQ(holding.position[corner], turned.position[corner]);
  EXPECT_LT(h.flipsAfter, flips / 4);
  std::vector<uint8_t> all(grid.vertexUv.size(), 1);
  cubist::MapSamples frozen = turned;
  EXPECT_EQ(cubist::untangleMap(none.mesh, grid, frozen, {}, all).flipsAfter, flips);
  EXPECT_EQ(frozen.position, turned.position);
}

// The last repair lays a fold out again in a chart of M: a 3 x 3 patch of the cube's grid
// mirrored on the sphere (every triangle in it turned over) opens with no untangling at all,
// by Tutte's embedding in the harmonic chart around its first fold; held vertices keep it shut.
TEST(PolycubeMap, FoldsAreLaidOutAgainInAChartOfTheMesh) {
  const auto [cube, surface, none] = cubeOntoSphere();
  cubist::PolycubeMapOptions options;
  options.levels = 4;
  auto result = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
  ASSERT_EQ(result.metrics.flippedElements, 0u);
  const auto& grid = result.grid;
  result.map = mirroredPatch(grid, result.map, 7, 9);
  const cubist::MapSamples turned = result.map;
  const std::size_t flips = cubist::flippedGridTriangles(none.mesh, grid, turned).size();
  ASSERT_GT(flips, 4u);
  cubist::UntangleOptions nothing;  // no Laplacian rounds, vertex moves or energy: the chart alone
  nothing.maxRounds = 0;
  nothing.vertexSweeps = 0;
  nothing.energyRounds = 0;
  cubist::MapSamples without = turned;
  ASSERT_EQ(cubist::untangleMap(none.mesh, grid, without, nothing).flipsAfter, flips);
  const cubist::ChartRepairResult r = cubist::repairFoldsInCharts(none.mesh, grid, result.map, {}, nothing);
  std::printf("mirrored patch: %zu flips, %zu after the chart (%zu kept)\n", flips, r.after, r.repaired);
  EXPECT_EQ(r.before, flips);
  EXPECT_EQ(r.repaired, 1u);
  EXPECT_EQ(r.after, 0u);
  EXPECT_EQ(cubist::flippedGridTriangles(none.mesh, grid, result.map).size(), 0u);
  EXPECT_EQ(cubist::unfoldedFlips(none.mesh, grid, result.map).flipped.size(), 0u);
  std::size_t moved = 0;
  for (std::size_t v = 0; v < turned.position.size(); ++v) moved += turned.position[v] != result.map.position[v] ? 1 : 0;
  EXPECT_LT(moved, turned.position.size() / 20);  // only around the fold
  // Every vertex held: nothing moves, nothing is kept.
  cubist::MapSamples frozen = turned;
  const std::vector<uint8_t> all(grid.vertexUv.size(), 1);
  EXPECT_EQ(cubist::repairFoldsInCharts(none.mesh, grid, frozen, {}, nothing, all).repaired, 0u);
  EXPECT_EQ(frozen.position, turned.position);
}

// A spike on the sphere (one vertex pushed out a quarter of the radius: a cone of about 30
// degrees) is spanned by the smoothed grid as a chord; the capture moves a grid vertex onto its
// tip, the untangling holds it there, and nothing folds.
TEST(PolycubeMap, CaptureBringsTheGridOntoASpikesTip) {
  auto [cube, surface, none] = cubeOntoSphere();
  uint32_t top = 0;
  for (uint32_t v = 1; v < none.mesh.positions.size(); ++v)
    if (none.mesh.positions[v].z > none.mesh.positions[top].z) top = v;
  none.mesh.positions[top] *= 1.25;
  cubist::PolycubeMapOptions options;
  options.levels = 4;
  options.capture = false;
  const auto passedBy = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
  options.capture = true;
  const auto captured = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
  std::printf("spike: mesh -> grid %.5f without the capture, %.5f with (%zu captured, %zu released), %zu / %zu flips\n",
              passedBy.metrics.meshToGrid, captured.metrics.meshToGrid, captured.capture.captured,
              captured.capture.released, passedBy.metrics.flippedElements, captured.metrics.flippedElements);
  EXPECT_GT(passedBy.metrics.meshToGrid, 0.02);
  EXPECT_FALSE(captured.capture.skipped);
  EXPECT_GE(captured.capture.captured, 1u);
  EXPECT_LT(captured.metrics.meshToGrid, 0.006);
  EXPECT_EQ(captured.metrics.flippedElements, 0u);
  EXPECT_LT(captured.metrics.angleDistortion, passedBy.metrics.angleDistortion + 0.02);

  // The few far samples measured against every quad, or all of them with the BVH: the same.
  for (const std::size_t few : {std::size_t(0), std::size_t(1) << 30}) {
    options.capturing.fewSamples = few;
    const auto again = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
    EXPECT_EQ(again.capture.uncovered, captured.capture.uncovered) << few;
    EXPECT_EQ(again.capture.captured, captured.capture.captured) << few;
    EXPECT_EQ(again.map.position, captured.map.position) << few;
  }
}

// The other way: a cap of the grid squeezed toward the pole leaves a ring of quads stretched
// into chords through the sphere's inside. The image's far samples pull corners of those
// quads back onto M (M's own samples left out: their threshold is set past the sphere).
TEST(PolycubeMap, CaptureBringsChordsThroughTheInsideOntoTheSurface) {
  const auto [cube, surface, none] = cubeOntoSphere();
  cubist::PolycubeMapOptions options;
  options.levels = 3;
  options.capture = false;
  auto result = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
  const cubist::SurfaceQuery meshQuery(none.mesh);
  for (std::size_t v = 0; v < result.map.position.size(); ++v) {
    const glm::dvec3 p = glm::normalize(result.map.position[v]);
    const double polar = std::acos(std::clamp(p.z, -1.0, 1.0));
    if (polar >= 0.8 || std::hypot(p.x, p.y) == 0.0) continue;
    const double squeezed = 0.3 * polar, azimuth = std::atan2(p.y, p.x);
    const glm::dvec3 q(std::sin(squeezed) * std::cos(azimuth), std::sin(squeezed) * std::sin(azimuth), std::cos(squeezed));
    const auto onMesh = meshQuery.closestPoint(q);
    ASSERT_TRUE(onMesh);
    result.map.position[v] = onMesh->point;
    result.map.meshTriangle[v] = onMesh->triangle;
  }
  const auto chordDistance = [&](const cubist::MapSamples& map) {
    return cubist::measureSurfaceDistance(none.mesh, meshQuery, cubist::mappedGrid(result.grid, map)).surfaceToMesh;
  };
  const double before = chordDistance(result.map);
  ASSERT_EQ(cubist::flippedGridTriangles(none.mesh, result.grid, result.map).size(), 0u);
  cubist::CaptureOptions imageOnly;
  imageOnly.threshold = 1.0;
  imageOnly.imageThreshold = 0.4 * before;
  cubist::MapSamples captured = result.map;
  cubist::CaptureResult c = cubist::captureUncoveredPoints(none.mesh, result.grid, captured, imageOnly);
  const std::size_t folds = cubist::flippedGridTriangles(none.mesh, result.grid, captured).size();
  const double moved = chordDistance(captured);
  cubist::untangleHoldingCaptures(none.mesh, result.grid, captured, {}, c);
  const double after = chordDistance(captured);
  std::printf("squeezed cap: grid -> mesh %.5f, %.5f after the captures, %.5f after %zu captures (%zu refused, %zu folds, %zu let go), %zu flips\n",
              before, moved, after, c.capturedImage, c.refused, folds, c.released,
              cubist::flippedGridTriangles(none.mesh, result.grid, captured).size());
  EXPECT_GT(before, 0.005);
  EXPECT_EQ(c.uncovered, 0u);
  EXPECT_GE(c.capturedImage, 1u);
  EXPECT_EQ(c.captured, c.capturedImage);
  EXPECT_LT(moved, 0.6 * before);
  EXPECT_LT(after, 0.6 * before);
  EXPECT_EQ(cubist::flippedGridTriangles(none.mesh, result.grid, captured).size(), 0u);
}

// A face of the cube made 4 times as wide on P (its grid vertices moved apart) squeezes the
// faces around it on M: the as-rigid-as-possible energy stays finite as a triangle collapses,
// so some fold; the barrier's grows without bound, so none does.
TEST(PolycubeMap, InjectiveRelaxationFoldsNothingWhereARAPFolds) {
  const auto [cube, surface, none] = cubeOntoSphere();
  cubist::PolycubeMapOptions options;
  options.levels = 3;
  const auto harmonic = cubist::buildPolycubeMap(none, cube, surface, options, "no strokes");
  ASSERT_EQ(harmonic.metrics.flippedElements, 0u);
  cubist::GridSurface grown = harmonic.grid;
  std::size_t moved = 0;
  for (glm::dvec3& p : grown.domain.positions)
    if (p.x > 0.59) {  // the +x face, x = 0.6: scaled about its centre in its own plane
      p.y *= 4.0;
      p.z *= 4.0;
      ++moved;
    }
  ASSERT_GT(moved, 0u);
  const cubist::SurfaceQuery meshQuery(none.mesh);
  const auto relaxed = [&](bool injective) {
    cubist::MapSamples map = harmonic.map;
    cubist::RelaxationOptions relaxation;
    relaxation.injective = injective;
    relaxation.coverageStiffness = 0.0;
    const auto r = cubist::relaxMap(none.mesh, meshQuery, grown, map, {}, relaxation);
    std::printf("%s: %d iterations, energy %.4f -> %.4f, flipped %zu -> %zu\n", injective ? "injective" : "ARAP",
                r.iterations, r.energyBefore, r.energyAfter, r.flipsBefore, r.flipsAfter);
    EXPECT_GT(r.iterations, 5);
    EXPECT_LT(r.energyAfter, r.energyBefore);
    EXPECT_EQ(cubist::distortionMetrics(none.mesh, harmonic.grid, map).flippedElements, r.flipsAfter);
    return r.flipsAfter;
  };
  EXPECT_GT(relaxed(false), 0u);
  EXPECT_EQ(relaxed(true), 0u);
}

// The patch maps carry a point of P to M and back to where it was, but for points near a patch
// boundary, where the two discs' boundary polygons (the same circle, different vertices) differ
// and the locator clamps onto the nearer one.
TEST(PatchParameterization, CarriesPointsToTheMeshAndBack) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 2;
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  const cubist::PatchParameterization patches(result.segmentation);
  const cubist::TriangleMesh& polycube = *result.segmentation.polycube.surface;
  const double diagonal = cubist::boundingBox(polycube.positions).diagonal();
  const glm::dvec3 weights(0.2, 0.3, 0.5);
  std::vector<double> errors;  // relative to the diagonal
  for (uint32_t t = 0; t < polycube.triangles.size(); t += 7) {
    const auto& f = polycube.triangles[t];
    const glm::dvec3 onP = weights.x * polycube.positions[f[0]] + weights.y * polycube.positions[f[1]] +
                           weights.z * polycube.positions[f[2]];
    const cubist::SurfacePoint onM = patches.toMesh(t, weights);
    EXPECT_EQ(result.segmentation.meshTrianglePatch[onM.triangle], result.segmentation.polycubeTrianglePatch[t]);
    const cubist::SurfacePoint back = patches.toPolycube(onM.triangle, onM.barycentric);
    errors.push_back(glm::distance(back.point, onP) / diagonal);
  }
  std::sort(errors.begin(), errors.end());
  const auto off = std::size_t(errors.end() - std::upper_bound(errors.begin(), errors.end(), 1e-9));
  // Measured: 15 of 3663 off by more than 1e-9, the worst by 0.0092; the rest within 1e-15.
  std::printf("P -> M -> P: %zu of %zu off, worst %.3g of the diagonal\n", off, errors.size(), errors.back());
  EXPECT_LT(double(off), 0.01 * double(errors.size()));
  EXPECT_LT(errors.back(), 0.02);
}

// Carrying the patch maps' own phi from S_2 to S_3 through them gives phi on S_3, as the
// coarse quads' points on P blend to the finer grid's, but near patch boundaries (above);
// carrying by closest points is off wherever M curves within a coarse cell.
TEST(PatchParameterization, CarryingThroughThePatchMapsReproducesThem) {
  const Inputs in = loadSample(true);
  cubist::PolycubeMapOptions options;
  options.levels = 2;
  const auto result = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, options, "strokes");
  const cubist::PatchParameterization patches(result.segmentation);
  const cubist::SurfaceQuery polycubeQuery(*result.segmentation.polycube.surface);
  const cubist::GridSurface coarse = cubist::refinePolycubeSurface(in.polycube, in.surface, 2);
  const cubist::GridSurface fine = cubist::refinePolycubeSurface(in.polycube, in.surface, 3);
  const cubist::MapSamples direct = cubist::composePatchMaps(patches, polycubeQuery, fine);
  const cubist::MapSamples coarseMap = cubist::composePatchMaps(patches, polycubeQuery, coarse);
  const double diagonal = cubist::boundingBox(in.strokes.mesh.positions).diagonal();
  const auto offShare = [&](const cubist::MapSamples& carried, double tolerance) {
    std::size_t off = 0;
    for (std::size_t v = 0; v < fine.domain.positions.size(); ++v)
      off += glm::distance(direct.position[v], carried.position[v]) > tolerance * diagonal;
    return double(off) / double(fine.domain.positions.size());
  };
  const double throughPatches = offShare(
      cubist::prolongateThroughPatches(patches, polycubeQuery, in.strokes.mesh, coarse, coarseMap, fine), 1e-9);
  const double byClosestPoints = offShare(cubist::prolongateMap(in.strokes.mesh, coarse, coarseMap, fine), 1e-9);
  std::printf("off by more than 1e-9: through the patch maps %.4f, by closest points %.4f\n", throughPatches,
              byClosestPoints);
  // Measured: 0.044 and 0.75.
  EXPECT_LT(throughPatches, 0.06);
  EXPECT_GT(byClosestPoints, 0.5);
}

// The Stanford bunny's ear loops alone, without the lattice beside them, and relaxed with the
// barrier at conformal blend 0.92, leave a map folded all over (the body one patch with two
// holes): the untangling leaves it as it is instead of working on it for minutes a pass, and
// says so (UntangleResult::skipped, which cubist-bake turns into a warning).
TEST(PolycubeMap, AMapFoldedAllOverIsReportedNotUntangled) {
  const cubist::LoadedMesh mesh = cubist::loadMesh(kContent / "meshes" / "stanford-bunny.obj", {.fillHoles = true});
  const cubist::Polycube polycube = cubist::readPolycube(kContent / "stanford-bunny.polycube.json");
  const cubist::PolycubeSurface surface = cubist::buildPolycubeSurface(polycube, "stanford-bunny.polycube.json");
  const cubist::SnappedStrokes strokes = cubist::snapStrokes(cubist::readStrokes(kContent / "stanford-bunny.strokes.json"),
                                                              mesh.mesh, cubist::triangulate(surface.mesh));
  cubist::PolycubeMapOptions options;
  options.levels = 5;
  options.latticeAlongNormals = true;
  options.relax = true;
  options.relaxation.conformalBlend = 0.92;
  options.relaxation = cubist::withBarrier(options.relaxation);
  const auto result = cubist::buildPolycubeMap(strokes, polycube, surface, options, "ears");
  EXPECT_TRUE(result.untangle.skipped);
  EXPECT_GT(result.untangle.flipsBefore, options.untangling.maxFolds);  // measured 328,039 flipped at the end
  EXPECT_GT(result.metrics.flippedElements, options.untangling.maxFolds);
}

}  // namespace
