// The displacement stage of a bake (displacement_stage.h).
#include "cubist/baker/pipeline/displacement_stage.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "cubist/baker/export/dense_export.h"
#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/displacement/displacement_metrics.h"
#include "cubist/baker/displacement/displacement.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/displacement/tile_packing.h"
#include "cubist/baker/common/stage_timer.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {
namespace {

// The grid a set of `channels`-vectors is quantised on: its rounding (half a step per channel)
// costs at most a quarter of the error the tiles may add.
double quantisationStep(double maxError, uint32_t channels) {
  return 2.0 * (maxError / 4.0) / std::sqrt(double(channels));
}

// Painted weights in [0, 1] to 1/128: 0 and 1 exact, 8 bits.
constexpr double kWeightStep = 1.0 / 128.0;

}  // namespace

DisplacementStageResult runDisplacementStage(Asset& asset, const TriangleMesh& mesh,
                                             const GridSurface& grid, const MapSamples& map,
                                             const DisplacementStageOptions& options, StageTimer* timer) {
  const auto begin = [&](const char* name) {
    if (timer) timer->begin(name);
  };
  const auto end = [&] {
    if (timer) timer->end();
  };
  DisplacementStageResult report;
  begin("acc patches");
  QuadMesh base;
  for (const glm::vec3& p : asset.base.positions) base.positions.emplace_back(p);
  base.quads = asset.base.quads;
  const AccPatches patches = buildAccPatches(base);
  const SurfaceQuery meshQuery(mesh);
  end();

  begin("displacement texels");
  const DisplacementBake baked = bakeDisplacement(base, patches, mesh, meshQuery, grid, map, options.bake);
  end();
  report.bakedTileSize = baked.displacement.size;
  report.texels = baked.texels;
  report.fallbackTexels = baked.fallbackTexels;
  report.fallbackShare = double(baked.fallbackTexels) / double(baked.texels);
  report.texelsPerSecond = double(baked.texels) / baked.seconds;

  begin("displacement mips and packing");
  const double diagonal = boundingBox(mesh.positions).diagonal();
  const std::vector<uint32_t> sizes =
      options.coarsenTiles ? chooseTileSizes(baked.displacement, {options.maxError * diagonal,
                                                                   displacement_sampling::kCubistTileMinResolution,
                                                                   &baked.surfaceNormals})
                           : std::vector<uint32_t>(base.quads.size(), baked.displacement.size);
  const EncodedTileSet encoded = encodeTileSet(buildTileChains(base, baked.displacement, sizes),
                                               quantisationStep(options.maxError * diagonal, baked.displacement.channels));
  asset.displacement = AssetDisplacement{options.bake.mode, packTileGeometry(base, sizes), encoded.set};
  end();
  for (const uint32_t r : sizes) {
    ++report.tileSizeCounts[displacement_sampling::cubistLog2(r)];
    for (uint32_t m = 0; m < displacement_sampling::cubistTileLevelCount(r); ++m)
      report.storedTexels += std::size_t((r >> m) + 1) * ((r >> m) + 1);
  }
  std::copy(std::begin(encoded.values), std::end(encoded.values), std::begin(report.valuesByWidth));
  report.quantisationStep = std::ldexp(1.0, encoded.exponent);
  report.quantisationError = encoded.largestError / diagonal;
  report.displacementBytes = 4 * asset.displacement->tiles.size() + encoded.set.bytes();
  if (options.keepFineTiles) report.fineTiles = baked.displacement;

  begin("dense surface");
  const DenseSurface dense = reconstructDenseSurface(asset, patches, report.bakedTileSize);
  report.denseVertices = dense.mesh.positions.size();
  report.denseQuads = dense.mesh.quads.size();
  report.denseOpenEdges = dense.openEdges;
  report.denseMeshBytes = 12 * dense.mesh.positions.size() + 2 * 12 * dense.mesh.quads.size();
  const SurfaceDistance distance =
      measureSurfaceDistance(mesh, meshQuery, dense.mesh, DistanceStatistics::largestAndRms);
  report.hausdorff = distance.hausdorff;
  report.rms = distance.rms;
  report.meshToDense = distance.meshToSurface;
  report.denseToMesh = distance.surfaceToMesh;
  const AccLimitDistance accLimit = measureAccToLimit(base, patches);
  report.accLimitMax = accLimit.max;
  report.accLimitRms = accLimit.rms;
  report.accLimitSamples = accLimit.samples;
  end();

  begin("heat maps");
  report.heat = measureHeatMaps(base, mesh, meshQuery, grid, map, {dense.mesh, dense.texelVertex, dense.resolution},
                                options.heat);
  if (options.writeHeatMaps) asset.heatMaps = encodeHeatMaps(base, report.heat, sizes, options.heat);
  end();

  if (options.keepDenseSurface) report.denseSurface = dense.mesh;
  return report;
}

MorphTargetReport addMorphTarget(Asset& asset, const std::string& name, const TriangleMesh& mesh,
                                 const GridSurface& grid, const MapSamples& map, uint32_t bakedTileSize,
                                 double maxError, const PaintedWeights* painted) {
  CUBIST_ASSERT(asset.displacement && asset.displacement->mode == DisplacementMode::Vector,
                "morph targets go with vector displacement");
  const AssetDisplacement& d = *asset.displacement;
  QuadMesh base;
  for (const glm::vec3& p : asset.base.positions) base.positions.emplace_back(p);
  base.quads = asset.base.quads;
  const AccPatches patches = buildAccPatches(base);
  const SurfaceQuery meshQuery(mesh);
  const FaceTiles tiles = bakeMapDifference(base, patches, mesh, meshQuery, grid, map, bakedTileSize);
  MorphTargetReport report;
  for (std::size_t k = 0; k + 2 < tiles.data.size(); k += 3)
    report.largestOffset = std::max(report.largestOffset, double(std::sqrt(tiles.data[k] * tiles.data[k] +
                                                                         tiles.data[k + 1] * tiles.data[k + 1] +
                                                                         tiles.data[k + 2] * tiles.data[k + 2])));
  std::vector<uint32_t> sizes(d.tiles.size());
  for (uint32_t f = 0; f < sizes.size(); ++f) sizes[f] = d.tile(f).size;
  const double diagonal = boundingBox(mesh.positions).diagonal();
  AssetMorphTarget target{
      name, encodeTileSet(buildTileChains(base, tiles, sizes), quantisationStep(maxError * diagonal, 3)).set,
      std::nullopt};
  if (painted) {
    double farthest = 0.0;
    const FaceTiles weights = bakeWeightTiles(base, mesh, meshQuery, grid, map, painted->surface.mesh,
                                              painted->surface.weights, painted->query, bakedTileSize, farthest);
    report.weightsDistance = farthest / diagonal;
    double sum = 0.0;
    for (const float w : weights.data) sum += double(w);
    report.meanWeight = sum / double(weights.data.size());
    target.weights = encodeTileSet(buildTileChains(base, weights, sizes), kWeightStep).set;
  }
  asset.morphTargets.push_back(std::move(target));
  return report;
}

}  // namespace cubist
