// report.json and the asset's metadata from a bake's typed results, and the writing of all a
// bake makes (bake.h).
#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <system_error>

#include <nlohmann/json.hpp>

#include "cubist/baker/common/obj_writer.h"
#include "cubist/baker/export/debug_output.h"
#include "cubist/baker/export/dense_export.h"
#include "cubist/baker/export/texture_export.h"
#include "cubist/baker/pipeline/bake.h"
#include "cubist/baker/pipeline/bake_cache.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/version.h"

namespace cubist {

using nlohmann::json;

void to_json(json& j, const MeshStage& s) {
  const MeshLoadReport& m = s.loaded.report;
  j = {{"path", s.path.string()},
       {"content_hash", s.contentHash},
       {"input_vertices", m.inputVertices},
       {"input_faces", m.inputFaces},
       {"vertices", s.loaded.mesh.positions.size()},
       {"triangles", s.loaded.mesh.triangles.size()},
       {"genus", m.genus},
       {"polygons_triangulated", m.polygonsTriangulated},
       {"degenerate_faces_dropped", m.degenerateFacesDropped},
       {"unreferenced_vertices_dropped", m.unreferencedVerticesDropped},
       {"components_dropped", m.componentsDropped},
       {"holes_filled", m.holesFilled},
       {"hole_triangles_added", m.holeTrianglesAdded},
       {"holes_inflated", m.holesInflated}};
  if (m.repaired) j["repair"] = m.repair;  // absent without --repair
}

void to_json(json& j, const StrokeStage& s) {
  json tunnels = json::array();
  for (std::size_t t = 0; t < s.tunnels.size(); ++t)
    tunnels.push_back({{"name", "tunnel-" + std::to_string(t + 1)},
                       {"mesh_field_value", s.tunnels[t].mesh.level},
                       {"polycube_field_value", s.tunnels[t].polycube.level},
                       {"mesh_length", s.tunnels[t].mesh.length},
                       {"polycube_length", s.tunnels[t].polycube.length}});
  const StrokeFile& f = s.file;
  const char* source = s.source == StrokeStage::Source::Automatic ? "automatic"
                       : s.source == StrokeStage::Source::File    ? "file"
                                                                   : "none";
  j = {{"path", s.path ? s.path->string() : ""},
       {"source", source},
       {"content_hash", s.contentHash},
       {"strokes_in_file", s.sketched},
       {"ignored_settings", f.ignoredSettings},
       {"tunnel_loops", tunnels},
       {"strokes_after_crossing_splits", s.snapped().meshStrokes.size()},
       {"crossings", s.snapped().crossingCount},
       {"control_points", s.snapped().controlPoints.size()}};
}

void to_json(json& j, const WorstPlace& p) {
  j = {{"value", p.value},
       {"position", {p.position.x, p.position.y, p.position.z}},
       {"base_face", p.face},
       {"uv", {p.uv.x, p.uv.y}},
       {"polycube_square", p.square},
       {"polycube_cell", {p.cell.x, p.cell.y, p.cell.z}},
       {"square_normal", std::array<const char*, 6>{"+x", "-x", "+y", "-y", "+z", "-z"}[std::size_t(p.axis)]},
       {"nearest_stroke", p.nearestStroke ? json(*p.nearestStroke) : json(nullptr)},
       {"stroke_distance", p.nearestStroke ? json(p.strokeDistance) : json(nullptr)}};
  if (p.measure == HeatMeasure::Area) j["area_ratio"] = p.areaRatio;
  if (p.measure == HeatMeasure::Distance) j["direction"] = p.meshToSurface ? "mesh_to_surface" : "surface_to_mesh";
}

void to_json(json& j, const HeatMeasureSummary& s) {
  j = {{"largest", s.largest}, {"mean", s.mean}, {"worst_places", s.worst}};
  if (!s.histogram.edges.empty())
    j["histogram"] = {{"edges", s.histogram.edges}, {"counts", s.histogram.counts}};
}

void to_json(json& j, const HeatMapResult& h) {
  j = json::object();
  for (std::size_t m = 0; m < kHeatMeasures; ++m) j[heatMeasureName(HeatMeasure(m))] = h.summary[m];
}

// The numbers the zero-input issue sets, of a map's metrics.
json mapNumbers(const MapMetrics& m) {
  return {{"flipped_elements", m.flippedElements}, {"hausdorff", m.hausdorff},
          {"angle_distortion", m.angleDistortion}, {"area_distortion", m.areaDistortion}};
}

namespace {

json mapOptionsReport(const PolycubeMapOptions& options) {
  return {{"levels", options.levels},
          {"lattice_samples", options.latticeSamples},
          {"lattice_pairing", !options.fittedSamples.empty() ? "fitted" : (options.latticeAlongNormals ? "normal" : "closest")},
          {"relaxed", options.relax},
          {"stretch_iterations", options.discs.stretchIterations},
          {"relax_conformal", options.relax ? json(options.relaxation.conformalBlend) : json(nullptr)},
          {"relax_coverage", options.relax ? json(options.relaxation.coverageStiffness) : json(nullptr)},
          {"relax_injective", options.relax ? json(options.relaxation.injective) : json(nullptr)}};
}

json mapRepairReport(const PolycubeMapResult& map) {
  return {{"capture_uncovered", map.capture.uncovered},
          {"captured_points", map.capture.captured},
          {"captured_image_points", map.capture.capturedImage},
          {"capture_refused", map.capture.refused},
          {"capture_released", map.capture.released},
          {"capture_skipped", map.capture.skipped},
          {"untangle_passes", map.untangle.passes},
          {"untangle_on_surface_before", map.untangleOnSurface.before},
          {"untangle_on_surface_after", map.untangleOnSurface.after},
          {"untangle_on_surface_kept", map.untangleOnSurface.kept},
          {"untangle_on_surface_charts_kept", map.untangleOnSurface.chartRepaired},
          {"chart_repair_folds_before", map.chartRepair.before},
          {"chart_repair_folds_after", map.chartRepair.after},
          {"chart_repair_kept", map.chartRepair.repaired},
          {"chart_repair_trials", map.chartRepair.trials},
          {"untangle_rounds", map.untangle.rounds},
          {"untangle_energy_rounds", map.untangle.energyRounds},
          {"untangle_energy_skipped", map.untangle.energySkipped},
          {"untangle_skipped", map.untangle.skipped},
          {"untangle_flips_before", map.untangle.flipsBefore},
          {"relaxation_iterations", map.relaxation.iterations},
          {"relaxation_pinned_vertices", map.relaxation.pinned},
          {"relaxation_energy_before", map.relaxation.energyBefore},
          {"relaxation_energy_after", map.relaxation.energyAfter},
          {"relaxation_flips_before", map.relaxation.flipsBefore},  // on the relaxation's first grid
          {"relaxation_flips_after", map.relaxation.flipsAfter}};   // on its last, before the carrying to S_n
}

json mapReport(const PolycubeMapOptions& options, const PolycubeMapResult& map) {
  json r = mapOptionsReport(options);
  r.update(mapRepairReport(map));
  const MapMetrics& m = map.metrics;
  r.update(json{
      {"correspondences", !map.defaultCorrespondences ? "strokes"
                          : options.fittedSamples.empty()
                              ? "default: no strokes were given, so the polycube's lattice vertices were "
                                "paired with their nearest mesh vertices"
                              : "default: no strokes were given, so the polycube was fitted onto the mesh and its "
                                "lattice vertices paired with the mesh vertices nearest to where the fit put them"},
      {"samples", map.samples},
      {"stroke_segments", map.segmentation.strokeSegments},
      {"paths_kept", map.segmentation.pathsKept},
      {"paths_rejected", map.segmentation.pathsRejected},
      {"pieces_joined", map.segmentation.piecesJoined},
      {"lattice_samples_offered", map.segmentation.pointSamplesOffered},
      {"lattice_samples_kept", map.segmentation.pointSamplesKept},
      {"patches", map.patchMaps.patches},
      {"patch_map_flips_mesh", map.patchMaps.flippedMeshTriangles},
      {"patch_map_flips_polycube", map.patchMaps.flippedPolycubeTriangles},
      {"grid_vertices", map.grid.domain.positions.size()},
      {"grid_quads", map.grid.domain.quads.size()},
      {"smoothing_iterations", map.smoothing.iterations},
      {"angle_distortion_before_smoothing", map.smoothing.angleBefore},
      {"angle_distortion_after_smoothing", map.smoothing.angleAfter},
      {"angle_distortion", m.angleDistortion},
      {"area_distortion", m.areaDistortion},
      {"flipped_elements", m.flippedElements},
      {"flipped_elements_unfolded", m.unfoldedFlipped},
      {"elements_unfolded_measured", m.unfoldedMeasured},
      {"elements", m.elements},
      {"hausdorff", m.hausdorff},
      {"hausdorff_mesh_to_grid", m.meshToGrid},
      {"hausdorff_grid_to_mesh", m.gridToMesh}});
  return r;
}

json polycubeReport(const BakeSettings& settings, const BakeResult& result) {
  const PolycubeStage& p = result.polycube;
  const bool decided = result.map.has_value();
  const std::optional<std::size_t> shown = p.shown(decided);
  const Polycube& polycube = shown ? p.simplifications[*shown].polycube : p.mapPolycube;
  const PolycubeSurface& surface = shown ? p.simplifiedSurfaces[*shown] : p.mapSurface;
  json r = {{"path", p.path.string()},
            {"source", p.automatic ? "automatic" : "file"},
            {"content_hash", p.keptHash},
            {"cells", polycube.cells.size()},
            {"squares", surface.squareAxis.size()},
            {"base_split", polycube.baseSplit},
            {"genus", surface.genus}};
  if (hasUnsimplified(polycube))
    r["map_made_on_unsimplified"] = {{"cells", p.mapPolycube.cells.size()}, {"squares", p.mapSurface.squareAxis.size()}};
  if (!p.automatic) return r;
  const AutoPolycube& a = p.autoPolycube;
  r["cell_size"] = p.mapPolycube.cellSize;
  r["target_squares"] = settings.automatic.baseFaces;  // base faces: squares times base_split squared
  r["max_corners"] = settings.automatic.maxCorners;
  r["corners"] = a.corners;  // irregular lattice vertices of the polycube the map is made on
  json splits = json::array();
  for (const SplitCandidate& c : a.splitsConsidered)
    splits.push_back({{"base_split", c.baseSplit}, {"target_squares", c.targetSquares}, {"squares", c.squares},
                      {"corners", c.corners}});
  r["splits_considered"] = splits;
  r["voxelisation_attempts"] = a.attempts;
  r["align"] = settings.automatic.alignment == PolycubeAlignment::PrincipalAxes ? "pca" : "none";
  r["thin_parts_separated"] = a.thinPartLoops.size();
  r["thin_parts_unmatched"] = a.thinPartsUnmatched;
  json offered = json::array();
  for (const SimplifiedPolycube& s : p.simplifications)
    offered.push_back({{"tolerance", s.tolerance}, {"cells_changed", s.cellsChanged}, {"irregularity_after", s.irregularity}});
  json simplification = {{"tolerance", settings.automatic.simplify ? settings.automatic.simplifyTolerance : 0.0},
                         {"irregularity_before", a.irregularity},
                         {"offered", offered}};
  if (decided) {
    json tried = json::array();
    for (const SimplificationTry& t : p.tried) {
      json entry = mapNumbers(t.metrics);
      entry["tolerance"] = t.tolerance;
      entry["missed"] = t.missed;
      tried.push_back(entry);
    }
    simplification["tried"] = tried;
    simplification["dropped"] = !p.simplifications.empty() && !p.kept;
    simplification["kept_tolerance"] = p.kept ? json(p.simplifications[*p.kept].tolerance) : json(nullptr);
    simplification["cells_changed"] = p.kept ? p.simplifications[*p.kept].cellsChanged : 0;
    simplification["irregularity_after"] = p.kept ? p.simplifications[*p.kept].irregularity : a.irregularity;
  }
  r["simplification"] = simplification;
  if (const auto& c = result.splitCompared)
    r["split_compared"] = {{"base_split", c->baseSplit},
                           {"coarse", c->coarse ? mapNumbers(*c->coarse) : json(nullptr)},
                           {"missed", c->missed},
                           {"one_face_per_square", mapNumbers(c->fine)},
                           {"kept", c->keptCoarse ? "coarse" : "one face per square"}};
  if (result.thinPartColumnsCompared)
    r["thin_part_columns_compared"] = {{"with", mapNumbers(result.thinPartColumnsCompared->withColumns)},
                                       {"without", mapNumbers(result.thinPartColumnsCompared->withoutColumns)}};
  return r;
}

// Vertex valence = number of quads around it (the surface is closed).
json baseReport(const QuadMesh& mesh, const BaseFitResult& fit) {
  std::vector<int> valence(mesh.positions.size(), 0);
  for (const auto& quad : mesh.quads)
    for (uint32_t v : quad) ++valence[v];
  std::map<int, int> histogram;
  int irregular = 0;
  for (int k : valence) {
    ++histogram[k];
    if (k != 4) ++irregular;
  }
  json h = json::object();
  for (const auto& [k, count] : histogram) h[std::to_string(k)] = count;
  // A face is a Regular patch where its four corners have valence 4 (acc_patches.h).
  std::size_t regular = 0;
  for (const auto& quad : mesh.quads)
    regular += std::all_of(quad.begin(), quad.end(), [&](uint32_t v) { return valence[v] == 4; }) ? 1 : 0;
  return {{"irregular_vertices", irregular},
          {"regular_patches", regular},
          {"gregory_patches", mesh.quads.size() - regular},
          {"regular_share", mesh.quads.empty() ? 0.0 : double(regular) / double(mesh.quads.size())},
          {"valence_histogram", h},
          {"faces", mesh.quads.size()},
          {"vertices", mesh.positions.size()},
          {"source", "reverse subdivision: Catmull-Clark limit least-squares fitted to S_n"},
          {"fit_samples", fit.samples},
          {"fit_rms_residual", fit.rmsResidual},
          {"fit_max_residual", fit.maxResidual}};
}

// Faces per tile size, by size.
json tileSizeCounts(const DisplacementStageResult& d) {
  json counts = json::object();
  for (std::size_t k = 0; k < std::size(d.tileSizeCounts); ++k)
    if (d.tileSizeCounts[k] != 0) counts[std::to_string(1u << k)] = d.tileSizeCounts[k];
  return counts;
}

json displacementReport(const BakeSettings& settings, const DisplacementStageResult& d, const MapMetrics& map) {
  const bool normalMode = settings.displacement == DisplacementKind::AlongNormal;  // rays: fallbacks
  return {{"mode", settings.displacement == DisplacementKind::AlongNormal ? "normal" : "vector"},
          {"baked_tile_size", d.bakedTileSize},
          {"tile_sizes", tileSizeCounts(d)},
          {"stored_texels", d.storedTexels},
          {"values_by_width", {{"4", d.valuesByWidth[0]}, {"8", d.valuesByWidth[1]}, {"16", d.valuesByWidth[2]}}},
          {"quantisation_step", d.quantisationStep},
          {"quantisation_error", d.quantisationError},
          {"vector_share", settings.displacement == DisplacementKind::AlongNormal ? 0.0 : 1.0},
          {"texels", d.texels},
          {"fallback_texels", normalMode ? json(d.fallbackTexels) : json(nullptr)},
          {"fallback_share", normalMode ? json(d.fallbackShare) : json(nullptr)},
          {"texels_per_second", d.texelsPerSecond},
          {"acc_to_limit_max", d.accLimitMax},
          {"acc_to_limit_rms", d.accLimitRms},
          {"acc_to_limit_samples", d.accLimitSamples},
          {"dense_vertices", d.denseVertices},
          {"dense_quads", d.denseQuads},
          {"dense_open_edges", d.denseOpenEdges},
          {"hausdorff", d.hausdorff},
          {"rms", d.rms},
          {"hausdorff_mesh_to_dense", d.meshToDense},
          {"hausdorff_dense_to_mesh", d.denseToMesh},
          {"hausdorff_grid", map.hausdorff},
          {"displacement_bytes", d.displacementBytes},
          {"dense_mesh_bytes", d.denseMeshBytes}};
}

json morphReport(const MorphStage& m, bool built) {
  json r = {{"name", m.name}, {"mesh", m.mesh}, {"strokes", m.strokes}};
  if (!built) return r;
  r["polycube_map"] = mapReport(m.mapOptions, m.map);
  r["largest_offset"] = m.added.largestOffset;
  if (m.painted)
    r["weights"] = {{"file", m.input.weightsPath->string()},
                    {"content_hash", *m.weightsHash},
                    {"farthest_texel", m.added.weightsDistance},
                    {"mean", m.added.meanWeight}};
  return r;
}

// What the asset says of how it was made: the Cubist version, the hashes of the polycube and
// strokes it was mapped with and the settings that shaped it. Not the cache key
// (bake_cache.h): that is of the bake's inputs, and a re-bake from the automatic polycube and
// strokes a bake wrote has other inputs but must give the same bytes.
std::string assetMetadata(const BakeSettings& settings, const BakeResult& result, const json& base) {
  const PolycubeMapOptions& o = result.mapOptions;
  json metadata = {
      {"generator", "cubist-bake"},
      {"cubist_version", kCubistVersion},
      {"inputs",
       {{"mesh", result.mesh.contentHash}, {"polycube", result.polycube.keptHash}, {"strokes", result.strokes.contentHash}}},
      {"settings",
       {{"fill_holes", settings.fillHoles},
        {"largest_component", settings.largestComponent},
        {"repair", settings.repair},
        {"snap_tolerance", settings.snapToleranceFraction},
        {"levels", settings.levels},
        {"smoothing_iterations", o.smoothing.maxIterations},
        {"stretch_iterations", o.discs.stretchIterations},
        {"relax", o.relax},
        {"relax_conformal", o.relax ? json(o.relaxation.conformalBlend) : json(nullptr)},
        {"relax_coverage", o.relax ? json(o.relaxation.coverageStiffness) : json(nullptr)},
        {"relax_injective", o.relax ? json(o.relaxation.injective) : json(nullptr)},
        {"tile_size", settings.tileSize ? json(*settings.tileSize) : json(nullptr)},
        {"baked_tile_size", result.displacement->bakedTileSize},
        {"max_error", settings.maxError},
        {"displacement", settings.displacement == DisplacementKind::AlongNormal ? "normal" : "vector"}}},
      {"base_mesh", base}};
  if (!result.morphs.empty()) {
    json targets = json::array();
    for (const MorphStage& m : result.morphs) {
      json target = {{"name", m.name}, {"mesh", m.mesh.contentHash}, {"strokes", m.strokes.contentHash}};
      if (m.weightsHash) target["weights"] = *m.weightsHash;
      targets.push_back(target);
    }
    metadata["morph_targets"] = targets;
  }
  return metadata.dump();
}

json stagesReport(const BakeResult& result) {
  json stages = json::array();
  for (const StageRecord& r : result.stages)
    stages.push_back({{"name", r.name}, {"seconds", r.seconds}, {"peak_memory_mib", r.peakMemoryMiB}});
  return stages;
}

}  // namespace

json BakeResult::report(const BakeSettings& settings) const {
  json r = {{"format", "cubist-report"}, {"version", 1}};
  r["cache"] = bakeCacheRecord(settings);
  r["mesh"] = mesh;
  r["polycube"] = polycubeReport(settings, *this);
  r["strokes"] = strokes;
  if (strokes.source == StrokeStage::Source::Automatic && !strokes.tunnels.empty()) {
    r["strokes"]["control_point_placement"] =
        controlPointPlacement == ControlPointPlacement::EndMiddle ? "end_middle" : "outermost";
    if (controlPointsCompared) {
      const auto numbers = [](const std::optional<MapMetrics>& m) { return m ? mapNumbers(*m) : json(nullptr); };
      r["strokes"]["control_points_compared"] = {{"outermost", numbers(outermostControlPointsMap)},
                                                 {"end_middle", numbers(endMiddleControlPointsMap)}};
    }
  }
  const bool built = map.has_value();
  if (!morphs.empty() && (built || mode == BakeMode::CheckInputs)) {
    r["morph_targets"] = json::array();
    for (const MorphStage& m : morphs) r["morph_targets"].push_back(morphReport(m, built));
  }
  if (mode == BakeMode::PolycubeOnly) r["stages_not_built"] = {"(--polycube-only: the polycube and strokes were written)"};
  if (mode == BakeMode::CheckInputs) r["stages_not_built"] = {"(inputs were only checked)"};
  if (built) {
    r["polycube_map"] = mapReport(mapOptions, *map);
    if (polycubeFitCompared)
      r["polycube_map"]["polycube_fit_compared"] = {{"fitted", mapNumbers(polycubeFitCompared->fitted)},
                                                    {"unfitted", mapNumbers(polycubeFitCompared->unfitted)},
                                                    {"kept", polycubeFit ? "fitted" : "unfitted"}};
    if (polycubeFit)
      r["polycube_map"]["polycube_fit"] = {{"scale", polycubeFit->scale},
                                           {"mean_distance_rigid", polycubeFit->meanDistanceRigid},
                                           {"mean_distance", polycubeFit->meanDistance}};
    if (polycube.kept) {
      r["polycube_map"]["carried_vertices"] = map->carriedVertices;
      r["polycube_map"]["filled_vertices"] = map->filledVertices;
    }
    r["base_mesh"] = baseReport(polycube.keptSurface().mesh, *base);
    r["displacement"] = displacementReport(settings, *displacement, map->metrics);
    r["heat_maps"] = displacement->heat;
    r["advice"] = heatMapAdvice(displacement->heat, map->metrics.flippedElements);
  }
  r["stages"] = stagesReport(*this);
  r["total_seconds"] = totalSeconds;
  r["warnings"] = warnings;
  return r;
}

std::vector<std::pair<std::filesystem::path, std::string>> BakeResult::generatedFiles(const BakeSettings& settings) const {
  if (!polycube.automatic) {
    if (derivedStrokesJson.empty()) return {};
    return {{automaticStrokesPath(settings.outputPath), derivedStrokesJson}};
  }
  return {{automaticPolycubePath(settings.outputPath), polycube.keptJson},
          {automaticStrokesPath(settings.outputPath), automaticStrokesJson}};
}

namespace {

// The automatic polycube.json and strokes.json; all or none.
void writeGeneratedFiles(const std::vector<std::pair<std::filesystem::path, std::string>>& files) {
  for (std::size_t i = 0; i < files.size(); ++i) {
    try {
      writeFileAtomically(files[i].first, files[i].second);
    } catch (...) {
      std::error_code ignored;
      for (std::size_t k = 0; k < i; ++k) std::filesystem::remove(files[k].first, ignored);
      throw;
    }
  }
}

// The asset and the report appear together or not at all.
void writeAssetAndReport(const BakeSettings& settings, const Asset& asset, const std::optional<std::string>& report) {
  writeAsset(settings.outputPath, asset);
  if (!report) return;
  try {
    writeFileAtomically(*settings.reportPath, *report);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(settings.outputPath, ignored);
    throw;
  }
}

// The files a person looks at; written from the kept result only, so they never decide it.
void writeExtraOutputs(const ExtraOutputs& extras, const BakeResult& result) {
  if (!result.map) return;
  const PolycubeMapResult& map = *result.map;
  if (extras.exportGrid) writeObj(*extras.exportGrid, mappedGrid(map.grid, map.map));
  if (extras.exportBase) writeObj(*extras.exportBase, result.base->base);
  if (extras.exportDense) writeDenseSurface(*extras.exportDense, *result.displacement->denseSurface);
  if (extras.exportTextures) writeTextureArrays(*extras.exportTextures, *result.displacement->fineTiles);
  if (extras.debugDir) {
    const SnappedStrokes& strokes = result.strokes.snapped();
    writeSegmentationDebug(*extras.debugDir, map.segmentation);
    writeDebugGrid(*extras.debugDir, map.grid, map.map, map.segmentation, strokes.polycube);
    writeDebugOutput(*extras.debugDir, result.mesh.loaded.mesh, result.polycube.mapSurface.mesh, &strokes);
  }
}

}  // namespace

void writeBakeOutputs(const BakeSettings& settings, const BakeResult& result) {
  const std::optional<std::string> report =
      settings.reportPath ? std::optional<std::string>(result.report(settings).dump(2) + "\n") : std::nullopt;
  if (settings.mode == BakeMode::CheckInputs) {
    if (report) writeFileAtomically(*settings.reportPath, *report);
    return;
  }
  const auto generated = result.generatedFiles(settings);
  writeGeneratedFiles(generated);
  if (settings.mode == BakeMode::PolycubeOnly) {
    if (report) writeFileAtomically(*settings.reportPath, *report);
    return;
  }
  Asset asset = *result.asset;
  asset.metadataJson = assetMetadata(settings, result, baseReport(result.polycube.keptSurface().mesh, *result.base));
  try {
    writeAssetAndReport(settings, asset, report);
  } catch (...) {
    std::error_code ignored;
    for (const auto& [path, text] : generated) std::filesystem::remove(path, ignored);
    throw;
  }
  writeExtraOutputs(settings.extras, result);
}

}  // namespace cubist
