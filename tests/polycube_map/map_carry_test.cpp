// Carrying a map made on one polycube to another on the same lattice (map_carry.h), on the sample
// bunny's map: unchanged squares keep their images bit for bit, and squares only the target has
// are laid onto those only the source has, so that what the map covered stays covered.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "cubist/baker/map/carry/map_carry.h"
#include "cubist/baker/pipeline/map_pipeline.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/error.h"
#include "generated_meshes.h"

namespace {

const std::filesystem::path kContent = CUBIST_CONTENT_DIR;

struct Sample {
  cubist::LoadedMesh mesh;
  cubist::Polycube polycube;
  cubist::PolycubeSurface surface;
  cubist::SnappedStrokes strokes;
  cubist::PolycubeMapOptions options;
  cubist::PolycubeMapResult map;
};

// The sample bunny's map with its strokes, at 4 levels to stay quick.
const Sample& sample() {
  static const Sample s = [] {
    Sample in;
    in.mesh = cubist::loadMesh(kContent / "meshes" / "bunny-small.off");
    in.polycube = cubist::readPolycube(kContent / "bunny-small.polycube.json");
    in.surface = cubist::buildPolycubeSurface(in.polycube, "bunny-small.polycube.json");
    in.strokes = cubist::snapStrokes(cubist::readStrokes(kContent / "bunny-small.strokes.json"), in.mesh.mesh,
                                     cubist::triangulate(in.surface.mesh));
    in.options.levels = 4;
    in.map = cubist::buildPolycubeMap(in.strokes, in.polycube, in.surface, in.options, "strokes");
    return in;
  }();
  return s;
}

// The polycube with one corner cell emptied: the first cell (in file order) whose removal keeps a
// valid polycube of genus 0 and that shows at least three faces.
cubist::Polycube withACornerCellEmptied(const cubist::Polycube& polycube) {
  for (std::size_t i = 0; i < polycube.cells.size(); ++i) {
    cubist::Polycube changed = polycube;
    changed.cells.erase(changed.cells.begin() + std::ptrdiff_t(i));
    const glm::ivec3 c = polycube.cells[i];
    int exposed = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int side : {-1, 1}) {
        glm::ivec3 n = c;
        n[axis] += side;
        exposed += std::find(polycube.cells.begin(), polycube.cells.end(), n) == polycube.cells.end();
      }
    if (exposed < 3) continue;
    try {
      if (cubist::buildPolycubeSurface(changed, "changed").genus == 0) return changed;
    } catch (const cubist::InputError&) {
    }
  }
  ADD_FAILURE() << "no corner cell can be emptied";
  return polycube;
}

TEST(MapCarry, ToTheSamePolycubeEveryImageIsKept) {
  const Sample& s = sample();
  const cubist::SurfaceQuery meshQuery(s.mesh.mesh);
  const cubist::GridSurface grid = cubist::refinePolycubeSurface(s.polycube, s.surface, s.options.levels);
  const cubist::CarriedMap carried =
      cubist::carryMap(meshQuery, s.polycube, s.map.grid, s.map.map, s.polycube, s.surface, grid);
  EXPECT_EQ(carried.kept, grid.domain.positions.size());
  EXPECT_EQ(carried.filled, 0u);
  EXPECT_TRUE(carried.map.position == s.map.map.position);
  EXPECT_TRUE(carried.map.meshTriangle == s.map.map.meshTriangle);
}

// A corner cell emptied: its squares go and the three inner faces of its neighbours come; the
// ring of grid vertices around them keeps its images and the inside is laid through a disc onto
// what the emptied squares covered. Measured on the bunny at 4 levels: 465 of 50690 grid
// vertices filled, the distance from M the map's own (0.00637), angle 1.110 -> 1.117, and
// flip-free after the untangling.
TEST(MapCarry, AnEmptiedCornerCellIsFilledThroughADiscAndStaysCovered) {
  const Sample& s = sample();
  ASSERT_EQ(s.map.metrics.flippedElements, 0u);
  const cubist::Polycube changed = withACornerCellEmptied(s.polycube);
  const cubist::PolycubeSurface changedSurface = cubist::buildPolycubeSurface(changed, "changed");
  const cubist::SurfaceQuery meshQuery(s.mesh.mesh);
  const cubist::GridSurface grid = cubist::refinePolycubeSurface(changed, changedSurface, s.options.levels);
  const cubist::CarriedMap carried =
      cubist::carryMap(meshQuery, s.polycube, s.map.grid, s.map.map, changed, changedSurface, grid);
  EXPECT_EQ(carried.kept + carried.filled, grid.domain.positions.size());
  EXPECT_GT(carried.filled, 0u);
  EXPECT_EQ(carried.discRegions, 1u);
  EXPECT_EQ(carried.harmonicRegions, 0u);

  const cubist::PolycubeMapResult result =
      cubist::carryPolycubeMap(s.map, s.strokes, s.polycube, changed, changedSurface, s.options);
  std::printf("carried: %zu kept, %zu filled; angle %.4f -> %.4f, hausdorff %.5f -> %.5f, %zu flipped\n",
              result.carriedVertices, result.filledVertices, s.map.metrics.angleDistortion,
              result.metrics.angleDistortion, s.map.metrics.hausdorff, result.metrics.hausdorff,
              result.metrics.flippedElements);
  EXPECT_EQ(result.metrics.flippedElements, 0u);
  EXPECT_LT(result.metrics.hausdorff, s.map.metrics.hausdorff * 1.25);
  EXPECT_LT(result.metrics.angleDistortion, s.map.metrics.angleDistortion + 0.02);
}

// A ring of 8 cells emptied around a cell of a slab's top layer: the squares only the target
// has (the ring's floor and walls, the standing cell's sides) form an annulus, not a disc within
// one loop, so they are filled harmonically from both rims and projected onto M; that keeps
// them on M's part the ring's squares covered. The source map here is the closest points of M to
// the slab's grid (M: the slab rounded).
TEST(MapCarry, AnAnnulusIsFilledHarmonicallyFromBothItsRims) {
  std::vector<glm::ivec3> cells;
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 5; ++z) cells.push_back({x, y, z});
  cubist::Polycube slab;
  slab.cellSize = 0.2;
  slab.cells = cells;
  cubist::Polycube ringed = slab;
  std::erase_if(ringed.cells, [](const glm::ivec3& c) {
    return c.y == 1 && c.x >= 1 && c.x <= 3 && c.z >= 1 && c.z <= 3 && !(c.x == 2 && c.z == 2);
  });
  const cubist::PolycubeSurface slabSurface = cubist::buildPolycubeSurface(slab, "slab"),
                                ringedSurface = cubist::buildPolycubeSurface(ringed, "ringed");
  const cubist::TriangleMesh mesh = cubist::test::roundedPolycubeMesh(slab, 3, 10);
  const cubist::SurfaceQuery meshQuery(mesh);
  const int levels = 3;
  const cubist::GridSurface slabGrid = cubist::refinePolycubeSurface(slab, slabSurface, levels),
                            ringedGrid = cubist::refinePolycubeSurface(ringed, ringedSurface, levels);
  cubist::MapSamples closest;
  for (const glm::dvec3& p : slabGrid.domain.positions) {
    const auto onMesh = meshQuery.closestPoint(p);
    closest.position.push_back(onMesh->point);
    closest.meshTriangle.push_back(onMesh->triangle);
  }
  const cubist::CarriedMap carried =
      cubist::carryMap(meshQuery, slab, slabGrid, closest, ringed, ringedSurface, ringedGrid);
  EXPECT_EQ(carried.harmonicRegions, 1u);
  EXPECT_EQ(carried.discRegions, 0u);
  EXPECT_EQ(carried.kept + carried.filled, ringedGrid.domain.positions.size());
  ASSERT_GT(carried.filled, 0u);
  // The ring's squares' images on the source side: what the filled vertices should lie among.
  std::vector<glm::dvec3> ringImages;
  for (uint32_t w = 0; w < slabGrid.domain.positions.size(); ++w) {
    const glm::dvec3 p = slabGrid.domain.positions[w];
    const bool onTheRing = std::abs(p.y - 0.4) < 1e-9 && p.x > 0.2 - 1e-9 && p.x < 0.8 + 1e-9 && p.z > 0.2 - 1e-9 &&
                           p.z < 0.8 + 1e-9;
    if (onTheRing) ringImages.push_back(closest.position[w]);
  }
  double farthestOffM = 0.0, farthestFromTheRing = 0.0;
  for (uint32_t v = 0; v < ringedGrid.domain.positions.size(); ++v) {
    if (!carried.filledVertex[v]) continue;
    const glm::dvec3 x = carried.map.position[v];
    farthestOffM = std::max(farthestOffM, meshQuery.closestPoint(x)->distance);
    double nearest = 1e300;
    for (const glm::dvec3& q : ringImages) nearest = std::min(nearest, glm::length(x - q));
    farthestFromTheRing = std::max(farthestFromTheRing, nearest);
  }
  std::printf("annulus: %zu filled; farthest off M %.2g, from the ring's images %.4f (cell 0.2)\n", carried.filled,
              farthestOffM, farthestFromTheRing);
  EXPECT_LT(farthestOffM, 1e-9);
  EXPECT_LT(farthestFromTheRing, 0.05);
}

}  // namespace
