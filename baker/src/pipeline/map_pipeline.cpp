#include "cubist/baker/pipeline/map_pipeline.h"
#include "cubist/baker/map/unfolded_flips.h"
#include "cubist/baker/map/multires.h"

#include "cubist/baker/map/carry/map_carry.h"

#include "cubist/baker/export/debug_output.h"
#include "cubist/baker/common/obj_writer.h"
#include "cubist/baker/common/surface_query.h"
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

uint32_t nearestCorner(const TriangleMesh& surface, const SurfacePoint& p) {
  const auto& t = surface.triangles[p.triangle];
  const glm::dvec3& w = p.barycentric;
  return w.x >= w.y && w.x >= w.z ? t[0] : (w.y >= w.z ? t[1] : t[2]);
}

std::vector<StrokePaths> strokePaths(const SnappedStrokes& snapped) {
  std::vector<StrokePaths> paths;
  for (std::size_t i = 0; i < snapped.meshStrokes.size(); ++i)
    paths.push_back({snapped.meshStrokes[i].name, snapped.meshStrokes[i].closed, snapped.meshStrokes[i].vertices,
                     snapped.polycubeStrokes[i].vertices});
  return paths;
}

// The finest level from 1 to `levels` whose grid, about squares x 4^k vertices, fits the budget
// (at least 1).
int relaxationCoarseLevel(std::size_t squares, int levels, int vertexBudget) {
  int coarse = 1;
  while (coarse < levels && (squares << (2 * (coarse + 1))) <= std::size_t(vertexBudget)) ++coarse;
  return std::min(coarse, levels);
}

}  // namespace

std::vector<PointSample> latticeVertexSamples(const PolycubeSurface& surface, const TriangleMesh& refinedPolycube,
                                              const TriangleMesh& mesh, bool alongNormals) {
  const SurfaceQuery onPolycube(refinedPolycube), onMesh(mesh);
  // Each lattice vertex's normal: the sum of its quads' (a corner's points diagonally out).
  std::vector<glm::dvec3> normal(surface.mesh.positions.size(), glm::dvec3(0.0));
  for (const auto& q : surface.mesh.quads) {
    const auto& P = surface.mesh.positions;
    const glm::dvec3 n = glm::cross(P[q[2]] - P[q[0]], P[q[3]] - P[q[1]]);
    for (uint32_t v : q) normal[v] += n;
  }
  std::vector<PointSample> samples;
  for (std::size_t v = 0; v < surface.mesh.positions.size(); ++v) {
    const glm::dvec3& p = surface.mesh.positions[v];
    const auto pp = onPolycube.closestPoint(p);
    auto pm = onMesh.closestPoint(p);
    // Along the normal (PolycubeMapOptions::latticeAlongNormals).
    const glm::dvec3 n = glm::normalize(normal[v]);
    std::optional<RayHit> best;
    if (alongNormals)
      for (const glm::dvec3& d : {n, -n}) {
        const auto hit = onMesh.intersect(p, d);
        if (hit && glm::dot(hit->geometricNormal, n) > 0.0 && (!best || hit->t < best->t)) best = hit;
      }
    if (best && best->t < 2.0 * pm->distance + 1e-12) {
      pm->triangle = best->triangle;
      pm->barycentric = best->barycentric;
    }
    samples.push_back({nearestCorner(mesh, *pm), nearestCorner(refinedPolycube, *pp),
                       "polycube vertex " + std::to_string(v)});
  }
  return samples;
}

std::vector<PointSample> fittedPointSamples(const std::vector<FittedSample>& fitted, const TriangleMesh& refinedPolycube,
                                            const TriangleMesh& mesh) {
  const SurfaceQuery onPolycube(refinedPolycube), onMesh(mesh);
  std::vector<PointSample> samples;
  for (std::size_t i = 0; i < fitted.size(); ++i)
    samples.push_back({nearestCorner(mesh, *onMesh.closestPoint(fitted[i].mesh)),
                       nearestCorner(refinedPolycube, *onPolycube.closestPoint(fitted[i].polycube)),
                       "fitted polycube point " + std::to_string(i)});
  return samples;
}

namespace {

// Tunnel loops cut the handles but say nothing about the rest of the surface.
bool onlyGeneratedStrokes(const SnappedStrokes& snapped) {
  return std::none_of(snapped.meshStrokes.begin(), snapped.meshStrokes.end(), [](const SurfaceStroke& s) { return !s.generated; });
}

// The map's last stages on its grid: capture, untangling, metrics.
void finishMap(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
               const PolycubeMapOptions& options, StageTimer* timer, PolycubeMapResult& result, bool capture = true) {
  const auto begin = [&](const char* stage) { if (timer) timer->begin(stage); };
  const auto end = [&] { if (timer) timer->end(); };
  if (options.capture && capture) {
    begin("capture");
    result.capture = captureUncoveredPoints(mesh, result.grid, result.map, options.capturing);
    end();
  }
  if (options.untangle) {
    begin("untangling");
    result.untangle = untangleHoldingCaptures(mesh, result.grid, result.map, options.untangling, result.capture);
    result.untangleOnSurface =
        untangleOnSurface(mesh, result.grid, result.map, options.untangling, result.capture.held,
                          options.repairInCharts ? &options.chartRepair : nullptr);
    if (result.untangleOnSurface.kept)
      result.untangle.flipsAfter = flippedGridTriangles(mesh, result.grid, result.map).size();
    if (options.repairInCharts && result.untangle.flipsAfter > 0) {
      result.chartRepair = repairFoldsInCharts(mesh, result.grid, result.map, options.chartRepair,
                                               options.untangling, result.capture.held);
      if (result.chartRepair.repaired > 0) result.untangle.flipsAfter = result.chartRepair.after;
    }
    end();
  }
  begin("metrics");
  result.metrics = distortionMetrics(mesh, result.grid, result.map);
  measureHausdorff(mesh, meshQuery, result.grid, result.map, result.metrics);
  const UnfoldedFlips unfolded = unfoldedFlips(mesh, result.grid, result.map);
  result.metrics.unfoldedFlipped = unfolded.flipped.size();
  result.metrics.unfoldedMeasured = unfolded.measured;
  end();
}

}  // namespace

Segmentation segmentForMap(const SnappedStrokes& snapped, const PolycubeSurface& surface,
                           const PolycubeMapOptions& options) {
  const std::vector<PointSample> points =
      !options.fittedSamples.empty()
          ? fittedPointSamples(options.fittedSamples, snapped.polycube, snapped.mesh)
      : options.latticeSamples || onlyGeneratedStrokes(snapped)
          ? latticeVertexSamples(surface, snapped.polycube, snapped.mesh, options.latticeAlongNormals)
          : std::vector<PointSample>{};
  return segment(snapped.mesh, snapped.polycube, strokePaths(snapped), points, options.segmentation);
}

PolycubeMapResult buildPolycubeMap(const SnappedStrokes& snapped, const Polycube& polycube,
                                   const PolycubeSurface& surface, const PolycubeMapOptions& options,
                                   const std::string& strokesName, StageTimer* timer) {
  const auto begin = [&](const char* stage) { if (timer) timer->begin(stage); };
  const auto end = [&] { if (timer) timer->end(); };
  PolycubeMapResult result;
  begin("segmentation");
  result.defaultCorrespondences = onlyGeneratedStrokes(snapped);
  result.segmentation = segmentForMap(snapped, surface, options);
  result.samples = result.segmentation.mesh.sampleVertex.size();
  if (!result.segmentation.inconsistency.empty())
    throw SegmentationMismatch(strokesName + ": " + result.segmentation.inconsistency, result.segmentation);

  end();

  begin("patch maps");
  const SurfaceQuery polycubeQuery(snapped.polycube), meshQuery(snapped.mesh);
  // The relaxation starts on a coarser grid, so that area can move between distant parts
  // cheaply, and carries phi level by level to S_n.
  int level = options.levels;
  int relaxLevels = 0;  // above the coarse one
  if (options.relax) {
    level = relaxationCoarseLevel(surface.mesh.quads.size(), level, options.relaxation.coarseVertexBudget);
    relaxLevels = options.relaxation.finerLevels;
  }
  result.grid = refinePolycubeSurface(polycube, surface, level);
  const PatchParameterization patches(result.segmentation, options.discs);
  result.patchMaps = patches.stats();
  result.map = composePatchMaps(patches, polycubeQuery, result.grid);
  end();
  const auto refineOnce = [&](bool throughPatches = false) {
    GridSurface finer = refinePolycubeSurface(polycube, surface, ++level);
    result.map = throughPatches
                     ? prolongateThroughPatches(patches, polycubeQuery, snapped.mesh, result.grid, result.map, finer)
                     : prolongateMap(snapped.mesh, result.grid, result.map, finer);
    result.grid = std::move(finer);
  };
  if (options.relax) {
    begin("relaxation");
    std::vector<glm::dvec3> samplePoints;
    for (uint32_t v : result.segmentation.polycube.sampleVertex) samplePoints.push_back(snapped.polycube.positions[v]);
    const int firstLevel = level;
    for (;;) {
      RelaxationOptions levelOptions = options.relaxation;
      if (level > firstLevel) {
        levelOptions.maxIterations = options.relaxation.fineIterations;
        levelOptions.cgIterations = options.relaxation.fineCgIterations;
      }
      const RelaxationResult r =
          relaxMap(snapped.mesh, meshQuery, result.grid, result.map, nearestGridVertices(result.grid, samplePoints),
                   levelOptions);
      if (level == firstLevel) {
        result.relaxation = r;
      } else {
        result.relaxation.iterations += r.iterations;
        result.relaxation.energyAfter = r.energyAfter;
        result.relaxation.flipsAfter = r.flipsAfter;
      }
      if (level >= std::min(options.levels, firstLevel + relaxLevels)) break;
      refineOnce(options.relaxation.carryThroughPatches);
    }
    // Each carrying to a finer level turns a folded cell into four and folds a few more where
    // M is thin for the coarse cells, so the folds are undone on every level before the next.
    const auto untangleHere = [&] {
      if (options.untangle && level < options.levels) untangleMap(snapped.mesh, result.grid, result.map, options.untangling);
    };
    untangleHere();
    while (level < options.levels) {
      refineOnce();
      untangleHere();  // on S_n the smoothing comes first, then the untangling
    }
    end();
  }
  if (options.smooth) {
    begin("global smoothing");
    result.smoothing = smoothMap(snapped.mesh, result.grid, result.map, options.smoothing);
    end();
  }
  finishMap(snapped.mesh, meshQuery, options, timer, result);
  return result;
}

PolycubeMapResult carryPolycubeMap(const PolycubeMapResult& made, const SnappedStrokes& snapped, const Polycube& from,
                                   const Polycube& to, const PolycubeSurface& toSurface,
                                   const PolycubeMapOptions& options, StageTimer* timer) {
  if (timer) timer->begin("map carrying");
  PolycubeMapResult result = made;
  result.grid = refinePolycubeSurface(to, toSurface, options.levels);
  const SurfaceQuery meshQuery(snapped.mesh);
  const CarriedMap carried =
      carryMap(meshQuery, from, made.grid, made.map, to, toSurface, result.grid, made.capture.held);
  result.map = carried.map;
  result.carriedVertices = carried.kept;
  result.filledVertices = carried.filled;
  // The captured tips stay held where they were carried; capturing again on the carried map
  // would pull at tips the first capture left alone (the armadillo's 3 folds two cells away
  // from every filled square).
  result.capture.held = carried.held;
  result.untangle = {};
  result.untangleOnSurface = {};
  result.chartRepair = {};
  if (options.smooth && options.carrySmoothingSteps > 0)
    smoothMapAround(snapped.mesh, result.grid, result.map, carried.filledVertex, carried.held,
                    options.carrySmoothingRings, options.carrySmoothingSteps, options.smoothing.step);
  // One stage: the map's own capture, untangling and metrics stages came before. The debug grid
  // is the kept map's (writeDebugGrid), which a later carrying may not be.
  finishMap(snapped.mesh, meshQuery, options, nullptr, result, false);
  if (timer) timer->end();
  return result;
}


}  // namespace cubist
