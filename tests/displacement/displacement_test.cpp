// Displacement on the bunny-small bake (levels 3): tiles of mixed sizes from the error, shared
// texels bit-identical at every level, a crack-free CPU reconstruction, the quantisation, and
// the exports.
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

// Baked at `tile` (every face) or, with coarsen, from `tile` down where the error allows.
Baked bakeWith(uint32_t tile, DisplacementMode mode, bool coarsen, const DisplacementStageOptions& extra = {}) {
  const Bake& b = bunny();
  Baked out{b.asset, {}};
  DisplacementStageOptions options = extra;
  options.bake.tileSize = tile;
  options.bake.mode = mode;
  options.coarsenTiles = coarsen;
  options.maxError = 0.002;
  out.report = runDisplacementStage(out.asset, b.strokes.mesh, b.map.grid, b.map.map, options);
  return out;
}

// Baked at 16 and coarsened: faces of every size from 4 to 16.
const Baked& vectorBake() {
  static const Baked baked = bakeWith(16, DisplacementMode::Vector, true);
  return baked;
}

uint32_t largestTile(const Asset& asset) {
  uint32_t r = 0;
  for (uint32_t f = 0; f < asset.base.quads.size(); ++f) r = std::max(r, asset.displacement->tile(f).size);
  return r;
}

// Decoded values of texel (i, j) of face f's tile at level m, as bits.
std::vector<uint32_t> texel(const Asset& asset, uint32_t f, uint32_t m, uint32_t i, uint32_t j) {
  const AssetDisplacement& d = *asset.displacement;
  std::vector<uint32_t> bits;
  for (uint32_t c = 0; c < d.displacement.channels; ++c)
    bits.push_back(std::bit_cast<uint32_t>(tileValue(d.displacement, d.tile(f), f, m, i, j, c)));
  return bits;
}

// Every edge at every resolution its chain has: both faces' texels, each at its own level of
// that resolution, decode to the same bits; every corner holds one value at every level.
void expectSharedTexelsIdentical(const Asset& asset, const QuadMesh& base) {
  const AssetDisplacement& d = *asset.displacement;
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<uint32_t, int>>> edges;
  for (uint32_t f = 0; f < base.quads.size(); ++f)
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = base.quads[f][std::size_t(k)], b = base.quads[f][std::size_t((k + 1) % 4)];
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, k});
    }
  std::size_t checked = 0, levelsChecked = 0;
  for (const auto& [key, uses] : edges) {
    ASSERT_EQ(uses.size(), 2u);
    const auto [fa, ea] = uses[0];
    const auto [fb, eb] = uses[1];
    const ds::CubistTile ta = d.tile(fa), tb = d.tile(fb);
    const uint32_t e = ds::cubistTileEdgeSize(ta, ea);
    ASSERT_EQ(e, ds::cubistTileEdgeSize(tb, eb));
    ASSERT_EQ(e, std::min(ta.size, tb.size));
    for (uint32_t r = e; r >= ds::kCubistTileMinResolution; r /= 2) {
      const uint32_t ma = ds::cubistLog2(ta.size / r), mb = ds::cubistLog2(tb.size / r);
      for (uint32_t t = 0; t <= r; ++t) {
        const auto [ia, ja] = canonicalEdgeTexel(ea, ds::cubistTileEdgeReversed(ta.edgeFlags, ea), t, r);
        const auto [ib, jb] = canonicalEdgeTexel(eb, ds::cubistTileEdgeReversed(tb.edgeFlags, eb), t, r);
        ASSERT_EQ(texel(asset, fa, ma, ia, ja), texel(asset, fb, mb, ib, jb))
            << "faces " << fa << "/" << fb << " resolution " << r << " texel " << t;
        ++checked;
      }
      ++levelsChecked;
      if (r == ds::kCubistTileMinResolution) break;
    }
  }
  EXPECT_GT(checked, 0u);
  EXPECT_GT(levelsChecked, edges.size());  // coarser levels too
  std::map<uint32_t, std::vector<uint32_t>> vertexValue;
  for (uint32_t f = 0; f < base.quads.size(); ++f)
    for (int c = 0; c < 4; ++c)
      for (uint32_t m = 0; m < d.tile(f).levels; ++m) {
        const uint32_t r = d.tile(f).size >> m;
        const std::vector<uint32_t> value = texel(asset, f, m, (c == 1 || c == 2) ? r : 0, c >= 2 ? r : 0);
        const auto [it, inserted] = vertexValue.try_emplace(base.quads[f][std::size_t(c)], value);
        ASSERT_EQ(it->second, value) << "vertex " << base.quads[f][std::size_t(c)] << " face " << f << " level " << m;
      }
}

TEST(Displacement, TilesOfEverySizeFromTheError) {
  const Baked& baked = vectorBake();
  EXPECT_EQ(baked.report.bakedTileSize, 16u);
  EXPECT_GT(baked.report.tileSizeCounts[2], 0u);  // 4
  EXPECT_GT(baked.report.tileSizeCounts[3], 0u);  // 8
  EXPECT_GT(baked.report.tileSizeCounts[4], 0u);  // 16
  EXPECT_EQ(baked.report.tileSizeCounts[2] + baked.report.tileSizeCounts[3] + baked.report.tileSizeCounts[4],
            bunny().base.quads.size());
  // The quantisation stays within its quarter of the error.
  EXPECT_LE(baked.report.quantisationError, 0.002 / 4.0);
  EXPECT_GT(baked.report.quantisationError, 0.0);
}

TEST(Displacement, SharedEdgeAndCornerTexelsAreBitIdenticalAtEveryLevel) {
  expectSharedTexelsIdentical(vectorBake().asset, bunny().base);
}

TEST(Displacement, ReconstructedSurfaceIsClosedAtEveryDensity) {
  const Baked& baked = vectorBake();
  const AccPatches patches = buildAccPatches(bunny().base);
  for (const uint32_t r : {32u, 16u, 8u, 4u, 2u}) {
    const DenseSurface dense = reconstructDenseSurface(baked.asset, patches, r);
    EXPECT_EQ(dense.openEdges, 0u) << "resolution " << r;
    // Closed genus 0: V - E + F = 2 with E = 2F for quads.
    EXPECT_EQ(long(dense.mesh.positions.size()) - long(dense.mesh.quads.size()), 2) << "resolution " << r;
  }
  // One face's copy of the texel in the middle of an edge of its own resolution, one step
  // off: that face's point there no longer welds to its neighbour's.
  Asset cracked = baked.asset;
  AssetDisplacement& d = *cracked.displacement;
  uint32_t face = 0;
  while (ds::cubistTileEdgeSize(d.tile(face), 0) != d.tile(face).size) ++face;
  const ds::CubistTile tile = d.tile(face);
  const uint32_t run = d.displacement.offsets[face], bits = ds::cubistTileValueBits(d.displacement.words[run]);
  uint32_t word = 0, shift = 0;
  ds::cubistTexelAddress(tile.size, 3, bits, 0, tile.size / 2, 0, 0, word, shift);
  d.displacement.words[run + 1 + 3 + word] ^= 1u << shift;
  EXPECT_GT(reconstructDenseSurface(cracked, patches, tile.size).openEdges, 0u);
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
  std::size_t checked = 0, mixed = 0;
  for (const auto& [key, uses] : edges) {
    ASSERT_EQ(uses.size(), 2u);
    const auto [fa, ea] = uses[0];
    const auto [fb, eb] = uses[1];
    mixed += baked.asset.displacement->tile(fa).size != baked.asset.displacement->tile(fb).size;
    const bool ra = ds::cubistTileEdgeReversed(patches.patches[fa].edgeFlags, ea);
    const bool rb = ds::cubistTileEdgeReversed(patches.patches[fb].edgeFlags, eb);
    for (const float density : {64.0f, 16.0f, 11.0f, 8.0f, 5.0f, 4.0f, 1.0f})
      for (int k = 0; k <= 64; ++k) {
        const float s = float(k) / 64.0f;  // canonical; w = s or 1 - s, both exact
        const glm::vec2 a = uvOn(ea, ra ? 1.0f - s : s), b = uvOn(eb, rb ? 1.0f - s : s);
        const glm::vec3 pa = displacedPosition(baked.asset, patches, fa, a.x, a.y, density);
        const glm::vec3 pb = displacedPosition(baked.asset, patches, fb, b.x, b.y, density);
        const glm::vec3 da = sampleDisplacement(baked.asset, fa, a.x, a.y, density);
        const glm::vec3 db = sampleDisplacement(baked.asset, fb, b.x, b.y, density);
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(std::bit_cast<uint32_t>(da[c]), std::bit_cast<uint32_t>(db[c]))
              << "displacement: faces " << fa << "/" << fb << " s " << s << " density " << density;
          ASSERT_EQ(std::bit_cast<uint32_t>(pa[c]), std::bit_cast<uint32_t>(pb[c]))
              << "faces " << fa << "/" << fb << " s " << s << " density " << density;
        }
        ++checked;
      }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(mixed, 10u);  // edges between faces of different sizes
}

TEST(Displacement, DenseSurfaceFollowsTheMesh) {
  const Baked& baked = vectorBake();
  const DisplacementStageResult& r = baked.report;
  EXPECT_EQ(r.texels, bunny().base.quads.size() * 289);
  EXPECT_EQ(r.fallbackTexels, 0u);  // vector mode casts no rays: phi at every texel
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
        const glm::vec3 a = displacedPosition(baked.asset, patches, f, u, v, 16.0f);
        const glm::vec3 b = displacedPosition(decoded, patches, f, u, v, 16.0f);
        EXPECT_EQ(a, b);
      }
}

TEST(Displacement, CoarseTilesCostLittleDistance) {
  const Baked fine = bakeWith(16, DisplacementMode::Vector, false);
  const Baked& coarse = vectorBake();
  EXPECT_LT(coarse.report.displacementBytes, fine.report.displacementBytes);
  EXPECT_LT(coarse.report.hausdorff, fine.report.hausdorff + 0.002);
  EXPECT_EQ(fine.report.tileSizeCounts[4], bunny().base.quads.size());
}

TEST(Displacement, NormalModeAndOtherTileSizes) {
  const Baked normal = bakeWith(16, DisplacementMode::Normal, false);
  ASSERT_TRUE(normal.asset.displacement.has_value());
  EXPECT_EQ(normal.asset.displacement->displacement.channels, 1u);
  EXPECT_EQ(largestTile(normal.asset), 16u);
  expectSharedTexelsIdentical(normal.asset, bunny().base);
  // Scalar displacement along ACC normals is not bit-watertight, but close to M.
  EXPECT_LT(normal.report.hausdorff, 2.0 * bunny().map.metrics.hausdorff + 2e-3);
  const Baked coarse = bakeWith(4, DisplacementMode::Vector, false);
  EXPECT_EQ(coarse.report.denseOpenEdges, 0u);
  EXPECT_EQ(coarse.asset.displacement->tile(0).levels, 1u);
  (void)decodeAsset(encodeAsset(normal.asset), "normal.cubist");
}

// A tile of (r+1)^2 texels per face from f(u, v), one channel.
FaceTiles fieldTiles(uint32_t r, std::size_t faces, double (*field)(double, double)) {
  FaceTiles t;
  t.size = r;
  t.channels = 1;
  t.data.resize(faces * (r + 1) * (r + 1));
  for (std::size_t f = 0; f < faces; ++f)
    for (uint32_t j = 0; j <= r; ++j)
      for (uint32_t i = 0; i <= r; ++i) *t.at(f, i, j) = float(field(double(i) / r, double(j) / r) * double(f + 1));
  return t;
}

TEST(TileSizes, FlatTilesGoCoarseAndDetailedOnesStay) {
  const FaceTiles planar = fieldTiles(32, 2, [](double u, double v) { return 0.01 * u + 0.02 * v; });
  for (const uint32_t r : chooseTileSizes(planar, {1e-6})) EXPECT_EQ(r, 4u);
  const FaceTiles bumpy = fieldTiles(32, 2, [](double u, double v) { return 0.01 * std::sin(40.0 * u) * std::cos(31.0 * v); });
  for (const uint32_t r : chooseTileSizes(bumpy, {1e-5})) EXPECT_EQ(r, 32u);
  // Between: the coarsest whose interpolation stays within the error, measured here.
  const FaceTiles wave = fieldTiles(32, 1, [](double u, double) { return 0.01 * std::sin(6.0 * u); });
  const uint32_t r = chooseTileSizes(wave, {2e-4}).front();
  EXPECT_GT(r, 4u);
  EXPECT_LT(r, 32u);
}

// Three channels: a wave along x on a surface whose normal is z or x.
FaceTiles waveAlongX(uint32_t r) {
  FaceTiles t;
  t.size = r;
  t.channels = 3;
  t.data.assign(std::size_t(r + 1) * (r + 1) * 3, 0.0f);
  for (uint32_t j = 0; j <= r; ++j)
    for (uint32_t i = 0; i <= r; ++i) t.at(0, i, j)[0] = float(0.01 * std::sin(6.0 * double(i) / r));
  return t;
}

TEST(TileSizes, MovesAlongTheSurfaceCountAtTheirShare) {
  const FaceTiles wave = waveAlongX(32);
  FaceTiles normalZ = wave, normalX = wave;
  for (std::size_t k = 0; k < wave.data.size(); k += 3) {
    normalZ.data[k] = 0.0f, normalZ.data[k + 1] = 0.0f, normalZ.data[k + 2] = 1.0f;
    normalX.data[k] = 1.0f, normalX.data[k + 1] = 0.0f, normalX.data[k + 2] = 0.0f;
  }
  const uint32_t plain = chooseTileSizes(wave, {2e-4}).front();
  const uint32_t across = chooseTileSizes(wave, {2e-4, 4, &normalX}).front();  // the wave moves off M
  const uint32_t along = chooseTileSizes(wave, {2e-4, 4, &normalZ}).front();   // the wave slides along M
  EXPECT_EQ(across, plain);
  EXPECT_LT(along, plain);
}

TEST(TileEncoding, ValuesDecodeWithinHalfAStepInTheNarrowestWidth) {
  const QuadMesh& base = bunny().base;
  FaceTiles fine = fieldTiles(8, base.quads.size(), [](double u, double v) { return 0.003 * std::sin(9.0 * u + 4.0 * v); });
  shareTexels(base, fine);
  const TileChains chains = buildTileChains(base, fine, std::vector<uint32_t>(base.quads.size(), 8));
  const EncodedTileSet encoded = encodeTileSet(chains, 1e-4);
  EXPECT_EQ(encoded.exponent, -14);  // the largest power of two at most 1e-4
  EXPECT_LE(encoded.largestError, std::ldexp(0.5, encoded.exponent));
  EXPECT_GT(encoded.values[1] + encoded.values[2], 0u);  // the larger faces' ranges need 8 or 16 bits
  EXPECT_EQ(encoded.set.offsets.size(), base.quads.size());
  // A constant field is 0 wide: 4 bits.
  FaceTiles flat = fieldTiles(8, base.quads.size(), [](double, double) { return 0.0; });
  const EncodedTileSet zero = encodeTileSet(buildTileChains(base, flat, std::vector<uint32_t>(base.quads.size(), 8)), 1e-4);
  EXPECT_EQ(zero.values[0], chains.faces.size() * (81 + 25));
  EXPECT_EQ(zero.largestError, 0.0);
}

TEST(DisplacementExport, DenseObjGltfAndExrTiles) {
  const fs::path out = fs::path(CUBIST_TEST_OUTPUT_DIR) / "displacement-export";
  fs::remove_all(out);
  fs::create_directories(out);
  DisplacementStageOptions options;
  options.keepDenseSurface = true;
  options.keepFineTiles = true;
  const Baked baked = bakeWith(8, DisplacementMode::Vector, true, options);
  writeDenseSurface(out / "dense.gltf", *baked.report.denseSurface);
  writeTextureArrays(out / "textures", *baked.report.fineTiles);
  std::ifstream gltfFile(out / "dense.gltf");
  const nlohmann::json gltf = nlohmann::json::parse(gltfFile);
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  EXPECT_EQ(gltf["accessors"][0]["count"], baked.report.denseVertices);
  EXPECT_EQ(gltf["accessors"][1]["count"], 6 * baked.report.denseQuads);

  writeDenseSurface(out / "dense.obj", reconstructDenseSurface(baked.asset, buildAccPatches(bunny().base), 8).mesh);
  std::ifstream obj(out / "dense.obj");
  std::size_t vertices = 0;
  for (std::string line; std::getline(obj, line);) vertices += line.rfind("v ", 0) == 0;
  EXPECT_EQ(vertices, baked.report.denseVertices);
  EXPECT_THROW(writeDenseSurface(out / "dense.ply", QuadMesh{}), InputError);

  // The EXR holds every face's full-precision fine tile, float, face by face.
  const FaceTiles& fine = *baked.report.fineTiles;
  auto in = OIIO::ImageInput::open((out / "textures" / "displacement.exr").string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.nchannels, 3);
  EXPECT_EQ(spec.get_int_attribute("cubist:tile_size"), 8);
  EXPECT_EQ(spec.get_int_attribute("cubist:faces"), int(bunny().base.quads.size()));
  std::vector<float> pixels(std::size_t(spec.width) * spec.height * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, pixels.data()));
  const int columns = spec.width / 9;
  for (std::size_t f = 0; f < bunny().base.quads.size(); f += 5)
    for (uint32_t c = 0; c < 3; ++c)
      EXPECT_EQ(pixels[(((f / columns) * 9 + 1) * std::size_t(spec.width) + (f % columns) * 9 + 1) * 3 + c],
                fine.at(f, 1, 1)[c]);
}

}  // namespace
}  // namespace cubist
