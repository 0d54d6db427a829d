// The bake's stages in the paper's order (bake.h): input, polycube, strokes, map, base mesh,
// displacement, morph targets. Every decision here is made on the stages' typed results.
#include "cubist/baker/pipeline/bake.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/displacement/patch_bounds.h"
#include "cubist/baker/export/debug_output.h"
#include "cubist/baker/pipeline/bake_inputs.h"
#include "cubist/engine/acc_patches.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// The automatic polycube. Where it gives thin parts columns of their own, their strokes must
// cut M and the polycube the map is made on alike once the lattice samples are added (the
// segmentation says); where they do not, it is built again without the columns, with a
// warning, so that a zero-input bake (or a re-bake from what --polycube-only wrote) never fails
// on strokes the baker wrote itself.
AutoPolycube automaticPolycube(const BakeSettings& settings, const TriangleMesh& mesh, int genus,
                               WarningSink& warnings) {
  const SurfaceQuery meshQuery(mesh);
  AutoPolycubeOptions autoOptions;
  autoOptions.targetSquares = settings.automatic.baseFaces;
  autoOptions.maxCorners = settings.automatic.maxCorners;
  autoOptions.alignPrincipalAxes = settings.automatic.alignment == PolycubeAlignment::PrincipalAxes;
  autoOptions.separateGluedParts = settings.automatic.thinPartColumns;
  autoOptions.simplifyTolerance = settings.automatic.simplify ? settings.automatic.simplifyTolerance : 0.0;
  const auto strokeProblem = [&](const AutoPolycube& built) -> std::string {  // empty when they segment alike
    try {
      const PolycubeSurface surface = buildPolycubeSurface(built.polycube, "automatic polycube");
      const TriangleMesh triangles = triangulate(surface.mesh);
      const AutoStrokes strokes = automaticStrokes(mesh, triangles, genus, built.polycube.rotation, built.thinPartLoops,
                                                   settings.automatic.controlPoints);
      const StrokeStage stage = loadStrokeStage(settings, {std::nullopt, &strokes.json}, mesh, triangles, genus);
      return segmentForMap(stage.snapped(), surface, mapOptionsFor(settings, built.polycube)).inconsistency;
    } catch (const InputError& error) {
      return error.what();
    }
  };
  AutoPolycube result = buildAutomaticPolycube(mesh, meshQuery, genus, autoOptions);
  if (result.thinPartLoops.empty()) return result;
  const std::string problem = strokeProblem(result);
  if (problem.empty()) return result;
  const std::size_t parts = result.thinPartLoops.size();
  warnings.warn("the automatic strokes around " + std::to_string(parts) +
                " thin part(s) do not cut the mesh and the polycube alike (" + problem +
                "); building the polycube without their columns");
  autoOptions.separateGluedParts = false;
  result = buildAutomaticPolycube(mesh, meshQuery, genus, autoOptions);
  result.thinPartsUnmatched = parts;
  return result;
}

void warnOfIgnoredSettings(const StrokeStage& strokes, WarningSink& warnings) {
  for (const std::string& field : strokes.file.ignoredSettings)
    warnings.warn(strokes.name + ": \"" + field + "\" ignored; settings are no longer read from strokes.json");
}

std::string missesOfTheBar(const MapMetrics& m, const SimplifiedMapBar& bar) {
  std::string misses;
  char text[96];
  const auto miss = [&](bool missed) {
    if (missed) misses += (misses.empty() ? "" : ", ") + std::string(text);
  };
  std::snprintf(text, sizeof text, "%zu folded grid triangles", m.flippedElements);
  miss(m.flippedElements > 0);
  std::snprintf(text, sizeof text, "angle distortion %.3f over %.3f", m.angleDistortion, bar.maxAngle);
  miss(m.angleDistortion > bar.maxAngle);
  std::snprintf(text, sizeof text, "area distortion %.3f over %.3f", m.areaDistortion, bar.maxArea);
  miss(m.areaDistortion > bar.maxArea);
  std::snprintf(text, sizeof text, "distance %.4f over %.4f of the diagonal", m.hausdorff, bar.maxHausdorff);
  miss(m.hausdorff > bar.maxHausdorff);
  return misses;
}

// The map made on the voxelisation carried to each simplification in turn (most changed first)
// until one meets the bar; a polycube.json's own carrying is kept as it says.
std::optional<PolycubeMapResult> carryToTheFirstWithinTheBar(PolycubeStage& polycube, const SimplifiedMapBar& bar,
                                                             const PolycubeMapOptions& options,
                                                             const PolycubeMapResult& made,
                                                             const SnappedStrokes& strokes, StageTimer& timer,
                                                             WarningSink& warnings) {
  for (std::size_t i = 0; i < polycube.simplifications.size(); ++i) {
    const SimplifiedPolycube& simplified = polycube.simplifications[i];
    PolycubeMapResult carried = carryPolycubeMap(made, strokes, polycube.mapPolycube, simplified.polycube,
                                                 polycube.simplifiedSurfaces[i], options, &timer);
    const std::string misses = polycube.automatic ? missesOfTheBar(carried.metrics, bar) : std::string();
    if (polycube.automatic) polycube.tried.push_back({simplified.tolerance, carried.metrics, misses});
    if (misses.empty()) {
      polycube.kept = i;
      return carried;
    }
    char tolerance[32];
    std::snprintf(tolerance, sizeof tolerance, "%g", simplified.tolerance);
    warnings.warn("the map carried to the polycube simplified at tolerance " + std::string(tolerance) +
                  " misses the bar (" + misses + "); " +
                  (i + 1 < polycube.simplifications.size() ? "trying a lighter simplification"
                                                           : "keeping the unsimplified polycube and its map"));
  }
  return std::nullopt;
}

void keepPolycubeJson(PolycubeStage& polycube, bool decided) {
  const std::optional<std::size_t> shown = polycube.shown(decided);
  if (polycube.automatic) {
    polycube.keptJson = shown ? polycube.simplifications[*shown].json : polycube.autoPolycube.json;
    polycube.keptHash = textHash(polycube.keptJson);
  } else {
    polycube.keptHash = contentHash(polycube.path);
  }
}

void mapStage(const BakeSettings& settings, BakeResult& result, StageTimer& timer, WarningSink& warnings) {
  result.mapOptions = mapOptionsFor(settings, result.polycube.mapPolycube);
  if (result.polycubeFit) {
    const PolycubeFit& fit = *result.polycubeFit;
    const Polycube& p = result.polycube.mapPolycube;
    // The points of P on a lattice kFittedSamplesPerCellEdge times finer than the cells'.
    for (std::size_t v = 0; v < fit.refined.positions.size(); ++v) {
      const glm::dvec3 cell =
          glm::transpose(p.rotation) * (fit.refined.positions[v] - p.origin) * (double(kFittedSamplesPerCellEdge) / p.cellSize);
      if (glm::length(cell - glm::round(cell)) < 1e-6)
        result.mapOptions.fittedSamples.push_back({fit.refined.positions[v], fit.fitted.positions[v]});
    }
  }
  const PolycubeMapResult made = buildPolycubeMap(result.strokes.snapped(), result.polycube.mapPolycube,
                                                  result.polycube.mapSurface, result.mapOptions, result.strokes.name,
                                                  &timer);
  std::optional<PolycubeMapResult> carried =
      carryToTheFirstWithinTheBar(result.polycube, settings.automatic.simplifiedMapBar, result.mapOptions, made, result.strokes.snapped(), timer, warnings);
  result.map = carried ? std::move(*carried) : made;
  keepPolycubeJson(result.polycube, true);
  if (result.map->untangle.skipped)  // the bake goes on: its report and asset show the folded map
    warnings.warn(result.strokes.name + ": the map folds " + std::to_string(result.map->untangle.flipsBefore) +
                  " grid triangles, too many to untangle (over " +
                  std::to_string(result.mapOptions.untangling.maxFolds) + "); add strokes where the mesh's parts meet");
}

Asset assetFromBaseMesh(const QuadMesh& base, const PolycubeSurface& surface) {
  Asset asset;
  asset.base.positions.reserve(base.positions.size());
  for (const glm::dvec3& p : base.positions) asset.base.positions.emplace_back(p);
  asset.base.quads = base.quads;
  asset.base.quadSquare = surface.quadSquare;
  return asset;
}

// The ACC patches the runtime builds from the asset: from its float positions.
AccPatches assetPatches(const AssetBaseMesh& base) {
  QuadMesh mesh;
  for (const glm::vec3& p : base.positions) mesh.positions.emplace_back(p);
  mesh.quads = base.quads;
  return buildAccPatches(mesh);
}

void baseAndDisplacementStages(const BakeSettings& settings, BakeResult& result, StageTimer& timer) {
  const PolycubeMapResult& map = *result.map;
  const PolycubeSurface& surface = result.polycube.keptSurface();
  {
    StageScope scope(&timer, "base mesh");
    result.base = fitBaseMesh(surface.mesh, map.grid.vertexBaseFace, map.grid.vertexUv, map.map.position);
    result.asset = assetFromBaseMesh(result.base->base, surface);
  }
  DisplacementStageOptions options;
  // Tiles are baked at the grid's resolution (within the tile sizes) and coarsened per face,
  // or at --tile for every face.
  options.bake.tileSize = uint32_t(
      settings.tileSize.value_or(std::clamp(1 << settings.levels, kMinTileSize, kMaxTileSize)));
  options.maxError = settings.maxError;
  options.coarsenTiles = !settings.tileSize.has_value();
  options.keepFineTiles = settings.extras.exportTextures.has_value();
  options.bake.mode =
      settings.displacement == DisplacementKind::AlongNormal ? DisplacementMode::Normal : DisplacementMode::Vector;
  options.keepDenseSurface = settings.extras.exportDense.has_value();
  options.writeHeatMaps = settings.heatMaps;
  result.displacement = runDisplacementStage(*result.asset, result.strokes.snapped().mesh, map.grid, map.map, options,
                                             &timer);
  describeWorstPlaces(result.displacement->heat, surface, result.strokes.snapped(),
                      boundingBox(result.strokes.snapped().mesh.positions).diagonal());
  {
    StageScope scope(&timer, "patch bounds");
    result.asset->patchBounds = computePatchBounds(*result.asset, assetPatches(result.asset->base));
  }
}

// Each morph target's own map on the same polycube and levels (carried to the kept
// simplification where there is one), its displacement taken on the first mesh's S_0 and tiles.
void morphStages(const BakeSettings& settings, BakeResult& result, StageTimer& timer) {
  const PolycubeStage& polycube = result.polycube;
  for (MorphStage& morph : result.morphs) {
    const PolycubeMapResult made = buildPolycubeMap(morph.strokes.snapped(), polycube.mapPolycube, polycube.mapSurface,
                                                    morph.mapOptions, morph.strokes.name, &timer);
    morph.map = polycube.kept ? carryPolycubeMap(made, morph.strokes.snapped(), polycube.mapPolycube,
                                                 polycube.keptPolycube(), polycube.keptSurface(), morph.mapOptions,
                                                 &timer)
                              : made;
    StageScope scope(&timer, "morph target displacement");
    std::optional<SurfaceQuery> paintedQuery;
    std::optional<PaintedWeights> painted;
    if (morph.painted) {
      paintedQuery.emplace(morph.painted->mesh);
      painted.emplace(PaintedWeights{*morph.painted, *paintedQuery});
    }
    morph.added = addMorphTarget(*result.asset, morph.name, morph.strokes.snapped().mesh, morph.map.grid, morph.map.map,
                                 result.displacement->bakedTileSize, settings.maxError, painted ? &*painted : nullptr);
  }
}

BakeResult bakeOnce(const BakeSettings& settings, WarningSink& warnings) {
  StageTimer timer(settings.showProgress, settings.onStage);
  BakeResult result;
  result.mode = settings.mode;
  {
    StageScope scope(&timer, "load mesh");
    result.mesh = loadMeshStage(settings, settings.meshPath);
  }
  if (const MeshRepairReport& repair = result.mesh.loaded.report.repair; repair.changes() > 0)
    warnings.warn(settings.meshPath.filename().string() + ": --repair changed the mesh: " + describeRepair(repair) +
                  " (report.json: mesh.repair)");
  {
    StageScope scope(&timer, settings.polycubePath ? "load polycube" : "automatic polycube");
    result.polycube = loadPolycubeStage(settings, result.mesh, warnings);
  }
  const TriangleMesh polycubeTriangles = triangulate(result.polycube.mapSurface.mesh);
  const int genus = result.mesh.loaded.report.genus;
  {
    StageScope scope(&timer, "load strokes");
    AutoStrokes autoStrokes;
    if (result.polycube.automatic)
      autoStrokes = automaticStrokes(result.mesh.loaded.mesh, polycubeTriangles, genus,
                                     result.polycube.mapPolycube.rotation, result.polycube.autoPolycube.thinPartLoops,
                                     settings.automatic.controlPoints);
    result.automaticStrokesJson = autoStrokes.json;
    result.strokes = loadStrokeStage(settings, {settings.strokesPath, result.polycube.automatic ? &autoStrokes.json : nullptr},
                                     result.mesh.loaded.mesh, polycubeTriangles, genus);
  }
  // A hand-made polycube with no strokes of the user's: its lattice vertices are the only
  // correspondences, and paired with M where P itself lies they bunch where the cubes are near M.
  // A strokes.json the fitted bake wrote holds no strokes either, so a bake from it fits again.
  // A polycube a zero-input bake wrote ("automatic") lies on M already, and its re-bake must
  // give that bake's asset.
  if (!result.polycube.automatic && !result.polycube.mapPolycube.automatic && result.strokes.sketched == 0 &&
      result.strokes.file.controlPoints.empty() &&
      settings.mode == BakeMode::Asset && settings.ablations.polycubeFit) {
    StageScope scope(&timer, "polycube fit");
    result.polycubeFit = fitPolycubeToMesh(polycubeTriangles, result.mesh.loaded.mesh);
    if (!settings.strokesPath) {
      const std::filesystem::path written = automaticStrokesPath(settings.outputPath);
      if (std::filesystem::exists(written))
        warnings.warn(written.string() + " exists and is kept; the strokes derived from the polycube's fit are not "
                      "written (bake with --strokes " + written.string() + " to use it)");
      else
        result.derivedStrokesJson = automaticStrokes(result.mesh.loaded.mesh, polycubeTriangles, genus).json;
    }
  }
  for (const MorphInput& input : settings.morphTargets) {
    StageScope scope(&timer, "load morph target");
    result.morphs.push_back(loadMorphStage(settings, input, result.polycube, polycubeTriangles));
  }
  warnOfIgnoredSettings(result.strokes, warnings);
  for (const MorphStage& morph : result.morphs) warnOfIgnoredSettings(morph.strokes, warnings);
  keepPolycubeJson(result.polycube, false);
  if (settings.mode == BakeMode::Asset) {
    try {
      mapStage(settings, result, timer, warnings);
    } catch (const SegmentationMismatch& mismatch) {
      if (!settings.extras.debugDir) throw;
      writeSegmentationDebug(*settings.extras.debugDir, mismatch.segmentation);
      throw InputError(std::string(mismatch.what()) + " (see segmentation-mesh.ply and segmentation-polycube.ply in " +
                       settings.extras.debugDir->string() + ")");
    }
    baseAndDisplacementStages(settings, result, timer);
    morphStages(settings, result, timer);
  }
  result.stages = timer.records();
  result.totalSeconds = timer.totalSeconds();
  result.warnings = warnings.messages();
  return result;
}

// Of two maps, the one with fewer folds, then the one nearer M.
bool betterMap(const MapMetrics& a, const MapMetrics& b) {
  if (a.flippedElements != b.flippedElements) return a.flippedElements < b.flippedElements;
  return a.hausdorff < b.hausdorff;
}

// The two maps of a comparison: the first bake's, and the alternative's.
struct ComparedMaps {
  MapMetrics first, alternative;
};

// A bake's alternative (the same inputs with one setting changed, made by `bakeAlternative`
// into warnings of its own) kept in place of `result`, with its warnings, where its map is
// better. Every comparison of the bake goes through here, so that each keeps by one rule.
ComparedMaps keepBetterOf(BakeResult& result, WarningSink& resultWarnings, const WarningSink& warnings,
                          const std::function<BakeResult(WarningSink&)>& bakeAlternative) {
  WarningSink second(warnings.echo());
  BakeResult other = bakeAlternative(second);
  const ComparedMaps compared{result.map->metrics, other.map->metrics};
  if (betterMap(other.map->metrics, result.map->metrics)) {
    result = std::move(other);
    resultWarnings = std::move(second);
  }
  return compared;
}

}  // namespace

// The polycube the map is made on (the voxelisation as it is, or the unsimplified one a
// polycube.json names) and the simplifications it may be carried to (map_carry.h).
PolycubeStage loadPolycubeStage(const BakeSettings& settings, const MeshStage& mesh, WarningSink& warnings) {
  PolycubeStage stage;
  stage.automatic = !settings.polycubePath;
  const int genus = mesh.loaded.report.genus;
  if (stage.automatic) {
    stage.path = automaticPolycubePath(settings.outputPath);
    stage.autoPolycube = automaticPolycube(settings, mesh.loaded.mesh, genus, warnings);
    stage.mapPolycube = stage.autoPolycube.polycube;
    stage.mapSurface = buildPolycubeSurface(stage.mapPolycube, "automatic polycube");
    stage.simplifications = stage.autoPolycube.simplifications;
  } else {
    stage.path = *settings.polycubePath;
    const Polycube given = readPolycube(stage.path);
    const std::string name = stage.path.filename().string();
    const bool carried = hasUnsimplified(given);
    stage.mapPolycube = carried ? unsimplifiedPolycube(given) : given;
    try {
      stage.mapSurface = buildPolycubeSurface(stage.mapPolycube, carried ? name + "'s unsimplified polycube" : name);
    } catch (const InputError& error) {
      if (!carried) throw;
      throw InputError(std::string(error.what()) +
                       " (or remove \"unsimplified\" from the polycube.json to map its own cells directly)");
    }
    if (carried)
      stage.simplifications.push_back(
          {0.0, given, {}, 0, given.unsimplifiedAdd.size() + given.unsimplifiedRemove.size(), 0});
  }
  const std::string name = stage.automatic ? "automatic polycube" : stage.path.filename().string();
  for (const SimplifiedPolycube& simplified : stage.simplifications)
    stage.simplifiedSurfaces.push_back(buildPolycubeSurface(simplified.polycube, name));
  if (!stage.automatic) {
    checkGenus(settings, stage.mapSurface, settings.meshPath, genus);
    if (!stage.simplifiedSurfaces.empty()) checkGenus(settings, stage.simplifiedSurfaces.front(), settings.meshPath, genus);
  }
  return stage;
}

// What of the bar a carried map misses; empty if none.
// Thin parts' columns cover parts the map would leave bare, but a column can also leave the map
// folded. Where it is folded, the bake without them is made too and the better map kept, with
// its polycube.json and strokes.json (so that a re-bake from them is the same).
BakeResult bakeComparingThinParts(const BakeSettings& settings, WarningSink& first, WarningSink& warnings) {
  BakeResult result = bakeOnce(settings, first);
  if (result.map && result.polycube.autoPolycube.thinPartLoops.size() > 0 && result.map->metrics.flippedElements > 0) {
    first.warn("the map with the thin parts' columns folds " + std::to_string(result.map->metrics.flippedElements) +
               " grid triangles; baking without them to compare");
    BakeSettings without = settings;
    without.automatic.thinPartColumns = false;
    const ComparedMaps compared =
        keepBetterOf(result, first, warnings, [&](WarningSink& sink) { return bakeOnce(without, sink); });
    result.thinPartColumnsCompared = ThinPartComparison{compared.first, compared.alternative};
  }
  return result;
}

// The corner budget's coarse polycube (auto_polycube.h, maxCorners) has fewer irregular
// vertices, but its map is made from fewer, farther lattice cells and can stretch more or lose
// a thin part. Where it misses the coarse bar (AutomaticPolycubeSettings::coarseMapBar), or its
// bake fails, the bake at one base face per square is made too and kept, unless that one misses
// the bar as well and folds more than the coarse one; so the budget never costs a map the
// voxelisation had.
BakeResult bakeComparingSplits(const BakeSettings& settings, WarningSink& first, WarningSink& warnings) {
  const bool budget = !settings.polycubePath && settings.mode == BakeMode::Asset && settings.automatic.maxCorners > 0;
  if (!budget) return bakeComparingThinParts(settings, first, warnings);
  std::optional<BakeResult> coarse;
  std::string missed;
  try {
    coarse = bakeComparingThinParts(settings, first, warnings);
    if (coarse->polycube.mapPolycube.baseSplit == 1) return std::move(*coarse);
    missed = missesOfTheBar(coarse->map->metrics, settings.automatic.coarseMapBar);
    if (missed.empty()) return std::move(*coarse);
  } catch (const InputError& error) {
    missed = error.what();
  }
  BakeSettings fine = settings;
  fine.automatic.maxCorners = 0;
  const int split = coarse ? coarse->polycube.mapPolycube.baseSplit : 0;
  const std::string message = "the map on the polycube split " +
                              (coarse ? std::to_string(split) + " x " + std::to_string(split) : std::string("coarser")) +
                              " for --max-corners missed the map's numbers (" + missed +
                              "); baked at one base face per square to compare";
  WarningSink second(warnings.echo());
  second.warn(message);
  BakeResult other = bakeComparingThinParts(fine, second, warnings);
  BakeResult::SplitComparison compared;
  compared.baseSplit = split;
  if (coarse) compared.coarse = coarse->map->metrics;
  compared.missed = missed;
  compared.fine = other.map->metrics;
  const bool fineMisses = !missesOfTheBar(other.map->metrics, settings.automatic.coarseMapBar).empty();
  // Both missing: the fine map unless it folds more (its angle and distance are the
  // voxelisation's, which the coarse one's were measured against).
  compared.keptCoarse =
      coarse && fineMisses && coarse->map->metrics.flippedElements < other.map->metrics.flippedElements;
  if (compared.keptCoarse) first.record(message);
  else first = std::move(second);
  BakeResult kept = compared.keptCoarse ? std::move(*coarse) : std::move(other);
  kept.splitCompared = compared;
  return kept;
}

// A zero-input bake of a mesh with handles whose map from the outermost control points folds,
// or whose automatic strokes fail, is made again from the ends' middles and the better map
// kept, with its files (auto_polycube.h: neither placement suits every shape). A failure of
// both is reported as the first one's.
BakeResult bake(const BakeSettings& settings, WarningSink& warnings) {
  validateBakeSettings(settings);
  WarningSink first(warnings.echo());
  const bool automatic = !settings.polycubePath && settings.mode == BakeMode::Asset &&
                         settings.automatic.controlPoints == ControlPointPlacement::Outermost;
  std::optional<BakeResult> result;
  std::exception_ptr firstError;
  std::string firstMessage;
  try {
    result = bakeComparingSplits(settings, first, warnings);
  } catch (const InputError& error) {
    // Only a mesh with handles has control points to place otherwise (its load is repeated
    // here only on this path, which is about to fail or bake again).
    if (!automatic || loadMeshStage(settings, settings.meshPath).loaded.report.genus == 0) throw;
    firstError = std::current_exception();
    firstMessage = error.what();
  }
  // The fit can pull two parts of P onto one part of M (bunny-small's 103-cell polycube: 64
  // folds), so a fitted map that folds is compared with the one from P as it lies.
  if (result && result->polycubeFit && result->map && result->map->metrics.flippedElements > 0) {
    first.warn("the map from the polycube's fit onto the mesh folds " +
               std::to_string(result->map->metrics.flippedElements) +
               " grid triangles; baking from the polycube as it lies to compare");
    BakeSettings unfitted = settings;
    unfitted.ablations.polycubeFit = false;
    const ComparedMaps compared =
        keepBetterOf(*result, first, warnings, [&](WarningSink& sink) { return bakeOnce(unfitted, sink); });
    result->polycubeFitCompared = BakeResult::FitComparison{compared.first, compared.alternative};
  }
  const bool retry = automatic && (!result || (result->mesh.loaded.report.genus > 0 && result->map &&
                                               result->map->metrics.flippedElements > 0));
  BakeSettings middles = settings;
  middles.automatic.controlPoints = ControlPointPlacement::EndMiddle;
  const auto bakeFromMiddles = [&](WarningSink& sink) {
    BakeResult other = bakeComparingSplits(middles, sink, warnings);
    other.controlPointPlacement = ControlPointPlacement::EndMiddle;
    return other;
  };
  if (retry && result) {
    first.warn("the map from control points at the ends' outermost vertices folds " +
               std::to_string(result->map->metrics.flippedElements) +
               " grid triangles; baking from the ends' middles to compare");
    result->controlPointsCompared = true;
    result->outermostControlPointsMap = result->map->metrics;
    try {
      const ComparedMaps compared = keepBetterOf(*result, first, warnings, bakeFromMiddles);
      result->controlPointsCompared = true;
      result->outermostControlPointsMap = compared.first;
      result->endMiddleControlPointsMap = compared.alternative;
    } catch (const InputError&) {
      // The middles' bake failed: the first bake stands, compared with nothing.
    }
  } else if (retry) {
    WarningSink second(warnings.echo());
    second.warn("the bake from control points at the ends' outermost vertices failed (" + firstMessage +
                "); baked from the ends' middles instead");
    try {
      result = bakeFromMiddles(second);
    } catch (const InputError&) {
      std::rethrow_exception(firstError);
    }
    result->controlPointsCompared = true;
    result->endMiddleControlPointsMap = result->map->metrics;
    first = std::move(second);
  }
  for (const std::string& message : first.messages()) warnings.record(message);
  result->warnings = warnings.messages();
  return std::move(*result);
}

BakeResult runBake(const BakeSettings& settings) {
  WarningSink warnings(stderr);
  BakeResult result = bake(settings, warnings);
  writeBakeOutputs(settings, result);
  return result;
}

}  // namespace cubist
