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
#include "cubist/baker/displacement/tile_packing.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {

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
  report.tileSize = baked.displacement.size;
  report.texels = baked.texels;
  report.fallbackTexels = baked.fallbackTexels;
  report.fallbackShare = double(baked.fallbackTexels) / double(baked.texels);
  report.texelsPerSecond = double(baked.texels) / baked.seconds;

  begin("displacement mips and packing");
  asset.displacement = packDisplacement(asset.base.quads, options.bake.mode,
                                        buildTileMips(base, baked.displacement, false),
                                        buildTileMips(base, baked.normals, true));
  end();
  const AssetDisplacement& d = *asset.displacement;
  report.tileLevels = d.tiles.front().levels;
  report.layerSize = d.displacement.layerSize;
  report.layers = d.displacement.layers;
  report.textureLevels = uint32_t(d.displacement.levels.size());
  for (const AssetTextureArray* a : {&d.displacement, &d.normals})
    for (const auto& level : a->levels) report.displacementBytes += 2 * level.size();

  begin("dense surface");
  const DenseSurface dense = reconstructDenseSurface(asset, patches, 0);
  report.denseVertices = dense.mesh.positions.size();
  report.denseQuads = dense.mesh.quads.size();
  report.denseOpenEdges = dense.openEdges;
  report.denseMeshBytes = 12 * dense.mesh.positions.size() + 2 * 12 * dense.mesh.quads.size();
  const SurfaceDistance distance = measureSurfaceDistance(mesh, meshQuery, dense.mesh);
  report.hausdorff = distance.hausdorff;
  report.meshToDense = distance.meshToSurface;
  report.denseToMesh = distance.surfaceToMesh;
  const AccLimitDistance accLimit = measureAccToLimit(base, patches);
  report.accLimitMax = accLimit.max;
  report.accLimitRms = accLimit.rms;
  report.accLimitSamples = accLimit.samples;
  end();

  if (options.keepDenseSurface) report.denseSurface = dense.mesh;
  return report;
}

MorphTargetReport addMorphTarget(Asset& asset, const std::string& name, const TriangleMesh& mesh,
                                 const GridSurface& grid, const MapSamples& map, const PaintedWeights* painted) {
  CUBIST_ASSERT(asset.displacement && asset.displacement->mode == DisplacementMode::Vector,
                "morph targets go with vector displacement");
  const AssetDisplacement& d = *asset.displacement;
  QuadMesh base;
  for (const glm::vec3& p : asset.base.positions) base.positions.emplace_back(p);
  base.quads = asset.base.quads;
  const AccPatches patches = buildAccPatches(base);
  const SurfaceQuery meshQuery(mesh);
  const FaceTiles tiles = bakeMapDifference(base, patches, mesh, meshQuery, grid, map, d.tileSize);
  MorphTargetReport report;
  for (std::size_t k = 0; k + 2 < tiles.data.size(); k += 3)
    report.largestOffset = std::max(report.largestOffset, double(std::sqrt(tiles.data[k] * tiles.data[k] +
                                                                         tiles.data[k + 1] * tiles.data[k + 1] +
                                                                         tiles.data[k + 2] * tiles.data[k + 2])));
  const TileLayout layout = chooseTileLayout(asset.base.quads.size(), d.tileSize);
  CUBIST_ASSERT(layout.layerSize == d.displacement.layerSize && layout.layers == d.displacement.layers,
                "the displacement was packed with the same layout");
  AssetMorphTarget target{name, packTileArray(buildTileMips(base, tiles, false), layout), std::nullopt};
  if (painted) {
    double farthest = 0.0;
    const FaceTiles weights = bakeWeightTiles(base, mesh, meshQuery, grid, map, painted->surface.mesh,
                                              painted->surface.weights, painted->query, d.tileSize, farthest);
    report.weightsDistance = farthest / boundingBox(mesh.positions).diagonal();
    double sum = 0.0;
    for (const float w : weights.data) sum += double(w);
    report.meanWeight = sum / double(weights.data.size());
    target.weights = packTileArray(buildTileMips(base, weights, false), layout);
  }
  asset.morphTargets.push_back(std::move(target));
  return report;
}

}  // namespace cubist
