// Displacement on the bunny-small bake (levels 3): shared texels bit-identical at every mip
// level, a crack-free CPU reconstruction, packing limits, and the exports.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubist/baker/base/base_fit.h"
#include "cubist/baker/export/dense_export.h"
#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/displacement/displacement.h"
#include "cubist/baker/pipeline/displacement_stage.h"
#include "cubist/baker/pipeline/map_pipeline.h"
#include "cubist/baker/export/texture_export.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/displacement/tile_packing.h"
#include "cubist/engine/acc_patches.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {
namespace {

namespace ds = displacement_sampling;
namespace fs = std::filesystem;

struct Bake {
  SnappedStrokes strokes;
  PolycubeMapResult map;
  Asset asset;  // base mesh only
  QuadMesh base;
};

const Bake& bunny() {
  static const std::unique_ptr<Bake> bake = [] {
    auto b = std::make_unique<Bake>();
    const fs::path content = CUBIST_CONTENT_DIR;
    const LoadedMesh loaded = loadMesh(content / "meshes/bunny-small.off");
    const Polycube polycube = readPolycube(content / "bunny-small.polycube.json");
    const PolycubeSurface surface = buildPolycubeSurface(polycube, "bunny-small.polycube.json");
    b->strokes = snapStrokes(readStrokes(content / "bunny-small.strokes.json"), loaded.mesh,
                             triangulate(surface.mesh));
    PolycubeMapOptions options;
    options.levels = 3;
    options.smoothing.maxIterations = 60;
    b->map = buildPolycubeMap(b->strokes, polycube, surface, options, "bunny-small.strokes.json");
    const BaseFitResult fit = fitBaseMesh(surface.mesh, b->map.grid.vertexBaseFace,
                                          b->map.grid.vertexUv, b->map.map.position);
    for (const glm::dvec3& p : fit.base.positions) b->asset.base.positions.emplace_back(p);
    b->asset.base.quads = fit.base.quads;
    b->asset.base.quadSquare = surface.quadSquare;
    for (const glm::vec3& p : b->asset.base.positions) b->base.positions.emplace_back(p);
    b->base.quads = fit.base.quads;
    return b;
  }();
  return *bake;
}

struct Baked {
  Asset asset;
  DisplacementStageResult report;
};

Baked bakeWith(uint32_t tile, DisplacementMode mode, const DisplacementStageOptions& extra = {}) {
  const Bake& b = bunny();
  Baked out{b.asset, {}};
  DisplacementStageOptions options = extra;
  options.bake.tileSize = tile;
  options.bake.mode = mode;
  out.report = runDisplacementStage(out.asset, b.strokes.mesh, b.map.grid, b.map.map, options);
  return out;
}

const Baked& vectorBake() {
  static const Baked baked = bakeWith(0, DisplacementMode::Vector);
  return baked;
}

// Halves of texel (i, j) of face f's tile at level m.
std::vector<uint16_t> texel(const AssetTextureArray& a, const DisplacementTile& t, uint32_t m,
                            uint32_t i, uint32_t j) {
  uint32_t x = 0, y = 0;
  ds::cubistTileOrigin(t, m, x, y);
  const std::size_t at = a.texelIndex(m, t.layer, x + i, y + j);
  return {a.levels[m].begin() + long(at), a.levels[m].begin() + long(at + a.channels)};
}

void expectSharedTexelsIdentical(const Asset& asset, const QuadMesh& base) {
  const AssetDisplacement& d = *asset.displacement;
  const uint32_t levels = d.tiles.front().levels;
  ASSERT_GT(levels, 1u);
  for (uint32_t m = 0; m < levels; ++m) {
    const uint32_t r = d.tileSize >> m;
    std::size_t checked = 0;
    for (const auto& group : sharedTexelGroups(base, r)) {
      for (const AssetTextureArray* a : {&d.displacement, &d.normals}) {
        const auto first = texel(*a, d.tiles[group[0].face], m, group[0].i, group[0].j);
        for (const SharedTexel& s : group) {
          ASSERT_EQ(texel(*a, d.tiles[s.face], m, s.i, s.j), first)
              << "level " << m << " face " << s.face << " texel " << s.i << "," << s.j;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 0u);
  }
}

TEST(Displacement, SharedEdgeAndCornerTexelsAreBitIdenticalAtEveryLevel) {
  expectSharedTexelsIdentical(vectorBake().asset, bunny().base);
}

TEST(Displacement, IrregularVerticesHoldOneValueAtEveryLevel) {
  const Baked& baked = vectorBake();
  const AssetDisplacement& d = *baked.asset.displacement;
  const AccPatches patches = buildAccPatches(bunny().base);
  std::size_t irregular = 0;
  std::map<uint32_t, std::vector<uint16_t>> level0;
  for (uint32_t f = 0; f < bunny().base.quads.size(); ++f)
    for (int c = 0; c < 4; ++c) {
      const uint32_t v = bunny().base.quads[f][std::size_t(c)];
      if (patches.valences[v] == 4) continue;
      ++irregular;
      for (uint32_t m = 0; m < d.tiles[f].levels; ++m) {
        const uint32_t r = d.tileSize >> m;
        const uint32_t i = (c == 1 || c == 2) ? r : 0, j = c >= 2 ? r : 0;
        const auto value = texel(d.displacement, d.tiles[f], m, i, j);
        const auto [it, inserted] = level0.try_emplace(v, value);
        EXPECT_EQ(it->second, value) << "vertex " << v << " face " << f << " level " << m;
      }
    }
  EXPECT_GT(irregular, 0u);
}

TEST(Displacement, ReconstructedSurfaceIsClosedAtEveryLevel) {
  const Baked& baked = vectorBake();
  const AccPatches patches = buildAccPatches(bunny().base);
  for (uint32_t m = 0; m < baked.asset.displacement->tiles.front().levels; ++m) {
    const DenseSurface dense = reconstructDenseSurface(baked.asset, patches, m);
    EXPECT_EQ(dense.openEdges, 0u) << "level " << m;
    // Closed genus 0: V - E + F = 2 with E = 2F for quads.
    EXPECT_EQ(long(dense.mesh.positions.size()) - long(dense.mesh.quads.size()), 2) << "level " << m;
  }
  // One face's copy of a texel in the middle of its first edge, changed: that face's point
  // there no longer welds to its neighbour's, which opens the two edges on each side.
  Asset cracked = baked.asset;
  AssetDisplacement& d = *cracked.displacement;
  uint32_t x = 0, y = 0;
  ds::cubistTileOrigin(d.tiles[0], 0, x, y);
  const std::size_t at = d.displacement.texelIndex(0, d.tiles[0].layer, x + d.tileSize / 2, y);
  for (uint32_t c = 0; c < d.displacement.channels; ++c) d.displacement.levels[0][at + c] ^= 0x0200;
  EXPECT_EQ(reconstructDenseSurface(cracked, patches, 0).openEdges, 4u);
}

TEST(Displacement, SharedEdgesGiveTheSamePositionFromBothFacesBetweenTexels) {
  const Baked& baked = vectorBake();
  const QuadMesh& base = bunny().base;
  const AccPatches patches = buildAccPatches(base);
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<uint32_t, int>>> edges;
  for (uint32_t f = 0; f < base.quads.size(); ++f)
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = base.quads[f][std::size_t(k)], b = base.quads[f][std::size_t((k + 1) % 4)];
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, k});
    }
  const auto uvOn = [](int edge, float w) {
    switch (edge) {
      case 0: return glm::vec2(w, 0.0f);
      case 1: return glm::vec2(1.0f, w);
      case 2: return glm::vec2(w, 1.0f);
      default: return glm::vec2(0.0f, w);
    }
  };
  std::size_t checked = 0;
  for (const auto& [key, uses] : edges) {
    ASSERT_EQ(uses.size(), 2u);
    const auto [fa, ea] = uses[0];
    const auto [fb, eb] = uses[1];
    const bool ra = ds::cubistTileEdgeReversed(patches.patches[fa].edgeFlags, ea);
    const bool rb = ds::cubistTileEdgeReversed(patches.patches[fb].edgeFlags, eb);
    for (uint32_t m = 0; m < baked.asset.displacement->tiles.front().levels; ++m)
      for (int k = 0; k <= 64; ++k) {
        const float s = float(k) / 64.0f;  // canonical; w = s or 1 - s, both exact
        const glm::vec2 a = uvOn(ea, ra ? 1.0f - s : s), b = uvOn(eb, rb ? 1.0f - s : s);
        const glm::vec3 pa = displacedPosition(baked.asset, patches, fa, a.x, a.y, m);
        const glm::vec3 pb = displacedPosition(baked.asset, patches, fb, b.x, b.y, m);
        const glm::vec3 da = sampleDisplacement(baked.asset, fa, a.x, a.y, m);
        const glm::vec3 db = sampleDisplacement(baked.asset, fb, b.x, b.y, m);
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(std::bit_cast<uint32_t>(da[c]), std::bit_cast<uint32_t>(db[c]))
              << "displacement: faces " << fa << "/" << fb << " s " << s << " level " << m;
          ASSERT_EQ(std::bit_cast<uint32_t>(pa[c]), std::bit_cast<uint32_t>(pb[c]))
              << "faces " << fa << "/" << fb << " s " << s << " level " << m;
        }
        ++checked;
      }
  }
  EXPECT_GT(checked, 1000u);
}

TEST(Displacement, DenseSurfaceFollowsTheMesh) {
  const Baked& baked = vectorBake();
  const DisplacementStageResult& r = baked.report;
  EXPECT_EQ(r.tileSize, 8u);
  EXPECT_EQ(r.texels, bunny().base.quads.size() * 81);
  EXPECT_LT(r.fallbackShare, 0.75);
  EXPECT_EQ(r.denseOpenEdges, 0u);
  // The dense surface is about as close to M as S_n is (it lands on M at the texels).
  EXPECT_LT(r.hausdorff, 1.5 * bunny().map.metrics.hausdorff + 1e-3);
  EXPECT_LT(r.accLimitMax, 0.05);
  EXPECT_GT(r.accLimitSamples, 0u);
}

// The distances skip samples whose previous closest point already bounds them below the
// largest so far, over a BVH of the quads: each must still be the largest of the samples'
// own closest-point distances, found one by one over the triangles.
TEST(Displacement, SurfaceDistanceIsTheLargestSampleDistance) {
  const TriangleMesh& mesh = bunny().strokes.mesh;
  QuadMesh surface = mappedGrid(bunny().map.grid, bunny().map.map);
  const BoundingBox box = boundingBox(mesh.positions);
  const double diagonal = box.diagonal();
  // Spikes out of the surface, the later ones a little taller (a search skipped on a loose
  // bound would keep an earlier one's height), and a dent into it.
  for (int k = 1; k <= 4; ++k) {
    glm::dvec3& spike = surface.positions[std::size_t(k) * surface.positions.size() / 6];
    spike += (0.03 + 0.003 * k) * diagonal * glm::normalize(spike - 0.5 * (box.min + box.max));
  }
  surface.positions[surface.positions.size() / 7] *= 0.9;
  const SurfaceQuery meshQuery(mesh), surfaceQuery(triangulate(surface));
  const SurfaceDistance d = measureSurfaceDistance(mesh, meshQuery, surface);
  double toSurface = 0.0, toMesh = 0.0;
  for (std::size_t i = 0; i < mesh.positions.size() + mesh.triangles.size(); ++i)
    toSurface = std::max(toSurface, surfaceQuery.closestPoint(meshDistanceSample(mesh, i))->distance);
  for (std::size_t q = 0; q < surface.quads.size(); ++q)
    for (const glm::dvec3& p : quadDistanceSamples(surface, q))
      toMesh = std::max(toMesh, meshQuery.closestPoint(p)->distance);
  EXPECT_NEAR(d.meshToSurface, toSurface / diagonal, 1e-12);
  EXPECT_NEAR(d.surfaceToMesh, toMesh / diagonal, 1e-12);
  EXPECT_GT(d.surfaceToMesh, 0.03);  // the tallest spike
  EXPECT_EQ(d.hausdorff, std::max(d.meshToSurface, d.surfaceToMesh));
  EXPECT_EQ(d.rms, 0.0);  // not asked for

  // With the RMS: the same largest distances, and the RMS of every sample's distance, M's and
  // the surface's pooled. The triangle overload on the same surface samples its triangles.
  double squares = 0.0, triangleSquares = 0.0;
  for (std::size_t i = 0; i < mesh.positions.size() + mesh.triangles.size(); ++i) {
    const double e = surfaceQuery.closestPoint(meshDistanceSample(mesh, i))->distance;
    squares += e * e;
  }
  triangleSquares = squares;
  for (std::size_t q = 0; q < surface.quads.size(); ++q)
    for (const glm::dvec3& p : quadDistanceSamples(surface, q)) {
      const double e = meshQuery.closestPoint(p)->distance;
      squares += e * e;
    }
  const std::size_t meshSamples = mesh.positions.size() + mesh.triangles.size();
  const SurfaceDistance withRms = measureSurfaceDistance(mesh, meshQuery, surface, DistanceStatistics::largestAndRms);
  EXPECT_EQ(withRms.meshToSurface, d.meshToSurface);
  EXPECT_EQ(withRms.surfaceToMesh, d.surfaceToMesh);
  EXPECT_EQ(withRms.hausdorff, d.hausdorff);
  EXPECT_NEAR(withRms.rms, std::sqrt(squares / double(meshSamples + 4 * surface.quads.size())) / diagonal, 1e-12);
  EXPECT_GT(withRms.rms, 0.0);
  EXPECT_LT(withRms.rms, withRms.hausdorff);

  const TriangleMesh triangles = triangulate(surface);
  const std::vector<glm::dvec3> samples = triangleDistanceSamples(triangles);
  // Vertices, centroids and edges once each: V + F + 3F/2 on a closed triangle mesh.
  EXPECT_EQ(samples.size(), triangles.positions.size() + triangles.triangles.size() * 5 / 2);
  double toTriangles = 0.0;
  for (const glm::dvec3& p : samples) {
    const double e = meshQuery.closestPoint(p)->distance;
    toTriangles = std::max(toTriangles, e);
    triangleSquares += e * e;
  }
  const SurfaceDistance t = measureSurfaceDistance(mesh, meshQuery, triangles, DistanceStatistics::largestAndRms);
  EXPECT_NEAR(t.meshToSurface, toSurface / diagonal, 1e-12);
  EXPECT_NEAR(t.surfaceToMesh, toTriangles / diagonal, 1e-12);
  EXPECT_EQ(t.hausdorff, std::max(t.meshToSurface, t.surfaceToMesh));
  EXPECT_NEAR(t.rms, std::sqrt(triangleSquares / double(meshSamples + samples.size())) / diagonal, 1e-12);
  const SurfaceDistance largestOnly = measureSurfaceDistance(mesh, meshQuery, triangles);
  EXPECT_EQ(largestOnly.hausdorff, t.hausdorff);
  EXPECT_EQ(largestOnly.rms, 0.0);
}

// A cube of n x n squares a face (corners shared between faces, not welded: only the surface
// matters here), side 1 from the origin, moved by `offset`.
TriangleMesh cubeMesh(int n, const glm::dvec3& offset) {
  TriangleMesh cube;
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {0.0, 1.0}) {
      const uint32_t first = uint32_t(cube.positions.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          glm::dvec3 p;
          p[axis] = side;
          p[(axis + 1) % 3] = double(i) / n;
          p[(axis + 2) % 3] = double(j) / n;
          cube.positions.push_back(p + offset);
        }
      const auto at = [&](int i, int j) { return first + uint32_t(i * (n + 1) + j); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          cube.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          cube.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
  return cube;
}

// A unit sphere of `rings` latitude bands and 2 * rings longitude segments.
TriangleMesh sphereMesh(int rings, const glm::dvec3& offset) {
  TriangleMesh sphere;
  const int segments = 2 * rings;
  const double pi = 3.14159265358979323846;
  sphere.positions.push_back(offset + glm::dvec3(0, 0, 1));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = pi * r / rings, phi = 2.0 * pi * s / segments;
      sphere.positions.push_back(offset +
                                 glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  sphere.positions.push_back(offset + glm::dvec3(0, 0, -1));
  const uint32_t south = uint32_t(sphere.positions.size() - 1);
  const auto at = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) {
    sphere.triangles.push_back({0, at(1, s), at(1, s + 1)});
    sphere.triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
    for (int r = 1; r + 1 < rings; ++r) {
      sphere.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      sphere.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  }
  return sphere;
}

// A triangle surface against itself is 0 away; against a copy moved by t, |t| (of the
// diagonal) at the samples that lie ahead of the move, and never more: p + t is on the copy.
TEST(SurfaceDistance, TriangleSurfaceAgainstAMovedCopy) {
  const TriangleMesh cube = cubeMesh(8, glm::dvec3(0.0));
  const SurfaceQuery cubeQuery(cube);
  const double diagonal = std::sqrt(3.0);
  const SurfaceDistance self = measureSurfaceDistance(cube, cubeQuery, cube, DistanceStatistics::largestAndRms);
  EXPECT_LT(self.hausdorff, 1e-12);
  EXPECT_LT(self.rms, 1e-12);
  // Along an axis: the faces across it are t apart, everywhere but within t of their edges.
  const double t = 0.01;
  const SurfaceDistance moved = measureSurfaceDistance(cube, cubeQuery, cubeMesh(8, glm::dvec3(t, 0.0, 0.0)),
                                                       DistanceStatistics::largestAndRms);
  EXPECT_NEAR(moved.hausdorff, t / diagonal, 1e-9);
  EXPECT_NEAR(moved.meshToSurface, t / diagonal, 1e-9);
  EXPECT_NEAR(moved.surfaceToMesh, t / diagonal, 1e-9);
  EXPECT_GT(moved.rms, 0.0);
  EXPECT_LT(moved.rms, moved.hausdorff);  // the faces along the move stay in place

  // Along any direction, on a sphere: |t| where the surface faces the move, less by the
  // facets' sag.
  const TriangleMesh sphere = sphereMesh(48, glm::dvec3(0.0));
  const SurfaceQuery sphereQuery(sphere);
  const glm::dvec3 move = 0.05 * glm::normalize(glm::dvec3(1.0, -2.0, 0.5));
  const double sphereDiagonal = boundingBox(sphere.positions).diagonal();
  const SurfaceDistance skew =
      measureSurfaceDistance(sphere, sphereQuery, sphereMesh(48, move), DistanceStatistics::largestAndRms);
  EXPECT_LE(skew.hausdorff, 0.05 / sphereDiagonal + 1e-12);
  EXPECT_NEAR(skew.hausdorff, 0.05 / sphereDiagonal, 0.01 * 0.05 / sphereDiagonal);
  EXPECT_GT(skew.rms, 0.0);
  EXPECT_LT(skew.rms, skew.hausdorff);
}

TEST(Displacement, AssetRoundTripKeepsTheSampledSurface) {
  const Baked& baked = vectorBake();
  const Asset decoded = decodeAsset(encodeAsset(baked.asset), "bunny.cubist");
  ASSERT_TRUE(decoded.displacement.has_value());
  const AccPatches patches = buildAccPatches(bunny().base);
  for (uint32_t f = 0; f < decoded.base.quads.size(); f += 7)
    for (const float u : {0.0f, 0.3f, 1.0f})
      for (const float v : {0.0f, 0.55f, 1.0f}) {
        const glm::vec3 a = displacedPosition(baked.asset, patches, f, u, v, 0);
        const glm::vec3 b = displacedPosition(decoded, patches, f, u, v, 0);
        EXPECT_EQ(a, b);
      }
}

TEST(Displacement, NormalModeAndOtherTileSizes) {
  const Baked normal = bakeWith(16, DisplacementMode::Normal);
  ASSERT_TRUE(normal.asset.displacement.has_value());
  EXPECT_EQ(normal.asset.displacement->displacement.channels, 1u);
  EXPECT_EQ(normal.report.tileSize, 16u);
  expectSharedTexelsIdentical(normal.asset, bunny().base);
  // Scalar displacement along ACC normals is not bit-watertight, but close to M.
  EXPECT_LT(normal.report.hausdorff, 2.0 * bunny().map.metrics.hausdorff + 2e-3);
  const Baked coarse = bakeWith(4, DisplacementMode::Vector);
  EXPECT_EQ(coarse.report.denseOpenEdges, 0u);
  EXPECT_EQ(coarse.asset.displacement->tiles.front().levels, 1u);
  (void)decodeAsset(encodeAsset(normal.asset), "normal.cubist");
}

TEST(TilePacking, LayoutsRespectTheLimits) {
  const TileLayout one = chooseTileLayout(200, 16);
  EXPECT_EQ(one.layers, 1u);
  EXPECT_GE(one.tilesPerLayer, 200u);
  EXPECT_LT(slotsPerLayer(one.layerSize / 2, 16), 200u);  // the smallest that fits
  const TileLayout many = chooseTileLayout(100000, 32);
  EXPECT_EQ(many.layerSize, 2048u);
  EXPECT_GT(many.layers, 1u);
  EXPECT_LE(many.layers, 2048u);
  EXPECT_GE(std::size_t(many.layers) * many.tilesPerLayer, 100000u);
  try {
    (void)chooseTileLayout(100000, 1024);
    FAIL() << "a layout that cannot exist was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--tile"), std::string::npos) << error.what();
  }
}

TEST(DisplacementExport, DenseObjGltfAndExrTextures) {
  const fs::path out = fs::path(CUBIST_TEST_OUTPUT_DIR) / "displacement-export";
  fs::remove_all(out);
  fs::create_directories(out);
  DisplacementStageOptions options;
  options.keepDenseSurface = true;
  const Baked baked = bakeWith(8, DisplacementMode::Vector, options);
  writeDenseSurface(out / "dense.gltf", *baked.report.denseSurface);
  writeTextureArrays(out / "textures", *baked.asset.displacement);
  std::ifstream gltfFile(out / "dense.gltf");
  const nlohmann::json gltf = nlohmann::json::parse(gltfFile);
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  EXPECT_EQ(gltf["accessors"][0]["count"], baked.report.denseVertices);
  EXPECT_EQ(gltf["accessors"][1]["count"], 6 * baked.report.denseQuads);

  writeDenseSurface(out / "dense.obj", reconstructDenseSurface(baked.asset, buildAccPatches(bunny().base)).mesh);
  std::ifstream obj(out / "dense.obj");
  std::size_t vertices = 0;
  for (std::string line; std::getline(obj, line);) vertices += line.rfind("v ", 0) == 0;
  EXPECT_EQ(vertices, baked.report.denseVertices);
  EXPECT_THROW(writeDenseSurface(out / "dense.ply", QuadMesh{}), InputError);

  const AssetDisplacement& d = *baked.asset.displacement;
  for (const auto& [name, array] : {std::pair{"displacement.exr", &d.displacement}, std::pair{"normals.exr", &d.normals}}) {
    auto in = OIIO::ImageInput::open((out / "textures" / name).string());
    ASSERT_TRUE(in) << name << ": " << OIIO::geterror();
    int subimages = 0;
    while (in->seek_subimage(subimages, 0)) ++subimages;
    EXPECT_EQ(subimages, int(array->layers));
    int levels = 0;
    while (in->seek_subimage(0, levels)) ++levels;
    EXPECT_EQ(levels, int(array->levels.size()));
    ASSERT_TRUE(in->seek_subimage(0, 1));
    std::vector<uint16_t> pixels(array->levels[1].size() / array->layers);
    ASSERT_TRUE(in->read_image(0, 1, 0, int(array->channels), OIIO::TypeDesc::HALF, pixels.data()));
    EXPECT_TRUE(std::equal(pixels.begin(), pixels.end(), array->levels[1].begin()));
  }
}

}  // namespace
}  // namespace cubist
