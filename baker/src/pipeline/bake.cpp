#include "cubist/baker/pipeline/bake.h"

#include <xxhash.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>

#include <glm/common.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <system_error>

#include "cubist/baker/polycube/auto_polycube.h"
#include "cubist/baker/base/base_fit.h"
#include "cubist/baker/export/debug_output.h"
#include "cubist/baker/common/obj_writer.h"
#include "cubist/baker/displacement/displacement.h"
#include "cubist/baker/pipeline/map_pipeline.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/common/stage_timer.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/strokes/tunnel_loops.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {
namespace {

using nlohmann::json;

std::string textHash(const std::string& bytes) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits(bytes.data(), bytes.size())));
  return std::string("xxh3:") + text;
}

std::string contentHash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return textHash(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
}

// Vertex valence = number of quads around it (the surface is closed).
json valenceSummary(const QuadMesh& mesh) {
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
  return {{"irregular_vertices", irregular}, {"valence_histogram", h}};
}

Asset assetFromBaseMesh(const QuadMesh& base, const PolycubeSurface& surface) {
  Asset asset;
  asset.base.positions.reserve(base.positions.size());
  for (const glm::dvec3& p : base.positions) asset.base.positions.emplace_back(p);
  asset.base.quads = base.quads;
  asset.base.quadSquare = surface.quadSquare;
  return asset;
}

// Both outputs appear together or not at all: if the report cannot be written, the asset
// that was already renamed into place is removed again.
void writeOutputs(const BakeOptions& options, const Asset& asset, const json& report) {
  writeAsset(options.outputPath, asset);
  if (!options.reportPath) return;
  try {
    writeFileAtomically(*options.reportPath, report.dump(2) + "\n");
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(options.outputPath, ignored);
    throw;
  }
}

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

// Fails before any work when an output could not be written at the end.
void checkOutputFolder(const std::optional<std::filesystem::path>& path, const char* flag) {
  if (!path || path->empty()) return;
  const std::filesystem::path folder = path->parent_path().empty() ? "." : path->parent_path();
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
    throw InputError(path->string() + ": the folder " + folder.string() +
                     " does not exist; create it or choose another " + flag);
}

// The mesh report of one loaded input mesh.
json meshReport(const std::filesystem::path& path, const LoadedMesh& loaded) {
  const MeshLoadReport& m = loaded.report;
  return {{"path", path.string()},
          {"content_hash", contentHash(path)},
          {"input_vertices", m.inputVertices},
          {"input_faces", m.inputFaces},
          {"vertices", loaded.mesh.positions.size()},
          {"triangles", loaded.mesh.triangles.size()},
          {"genus", m.genus},
          {"polygons_triangulated", m.polygonsTriangulated},
          {"degenerate_faces_dropped", m.degenerateFacesDropped},
          {"unreferenced_vertices_dropped", m.unreferencedVerticesDropped},
          {"components_dropped", m.componentsDropped},
          {"holes_filled", m.holesFilled},
          {"hole_triangles_added", m.holeTrianglesAdded}};
}

LoadedMesh loadInputMesh(const BakeOptions& options, const std::filesystem::path& path) {
  return loadMesh(path, {.fillHoles = options.fillHoles, .largestComponent = options.largestComponent});
}

void checkGenus(const BakeOptions& options, const PolycubeSurface& surface,
                const std::filesystem::path& meshPath, int genus) {
  if (surface.genus != genus) {
    throw InputError(options.polycubePath.string() + ": the polycube has genus " +
                     std::to_string(surface.genus) + " but the mesh " +
                     meshPath.filename().string() + " has genus " + std::to_string(genus) +
                     "; add or remove tunnels in the polycube so the two genera match");
  }
}

struct StrokeInput {
  std::string name;
  bool latticeAlongNormals = false;  // StrokeFile::latticeAlongNormals
  bool latticeSamples = false;       // --lattice-samples or StrokeFile::latticeSamples
  bool relax = false;                // StrokeFile::relax, then --relax / --no-relax
  int stretch = 0;                   // --stretch, else StrokeFile::stretch, else 0
  double relaxConformal = 0.0;       // --relax-conformal, else StrokeFile::relaxConformal, else 0
  bool relaxInjective = false;       // --relax-injective or StrokeFile::relaxInjective
  SnappedStrokes snapped;
  json report;
};

int cubesAlongLongestAxis(const Polycube& polycube) {
  glm::ivec3 lo = polycube.cells.front(), hi = lo;
  for (const glm::ivec3& c : polycube.cells) {
    lo = glm::min(lo, c);
    hi = glm::max(hi, c);
  }
  const glm::ivec3 extent = hi - lo + 1;
  return std::max({extent.x, extent.y, extent.z});
}

json tunnelReport(const std::vector<TunnelLoopPair>& loops) {
  json tunnels = json::array();
  for (std::size_t t = 0; t < loops.size(); ++t)
    tunnels.push_back({{"name", "tunnel-" + std::to_string(t + 1)},
                       {"mesh_field_value", loops[t].mesh.level},
                       {"polycube_field_value", loops[t].polycube.level},
                       {"mesh_length", loops[t].mesh.length},
                       {"polycube_length", loops[t].polycube.length}});
  return tunnels;
}

// Strokes from a file (or none), or the automatic ones (`generated` holds their text).
struct StrokeSource {
  std::optional<std::filesystem::path> path;
  const std::string* generated = nullptr;
};

StrokeInput loadStrokeInput(const BakeOptions& options, const StrokeSource& source,
                            const TriangleMesh& mesh, const TriangleMesh& polycubeTriangles,
                            int genus, const Polycube& polycube) {
  const std::optional<std::filesystem::path>& path = source.path;
  StrokeFile file = source.generated ? parseStrokes(*source.generated, "automatic strokes")
                                     : (path ? readStrokes(*path) : StrokeFile{});
  StrokeInput in;
  in.name = source.generated ? std::string("automatic strokes")
                             : (path ? path->filename().string() : std::string("default strokes"));
  const std::size_t sketched = file.strokes.size();
  TunnelStrokeOptions tunnelOptions;
  tunnelOptions.snapToleranceFraction = options.snapToleranceFraction;
  const std::vector<TunnelLoopPair> tunnels =
      addTunnelStrokes(file, mesh, polycubeTriangles, genus, cubesAlongLongestAxis(polycube), in.name, tunnelOptions);
  in.latticeAlongNormals = file.latticeAlongNormals;
  in.latticeSamples = options.latticeSamples || file.latticeSamples;
  in.relax = !options.noRelax && (options.relax || file.relax);
  in.stretch = options.stretchIterations.value_or(file.stretch.value_or(0));
  in.relaxConformal = options.relaxConformal.value_or(file.relaxConformal.value_or(0.0));
  in.relaxInjective = options.relaxInjective || file.relaxInjective;
  in.snapped = snapStrokes(file, mesh, polycubeTriangles,
                           {.snapToleranceFraction = options.snapToleranceFraction}, in.name);
  in.report = {{"path", path ? path->string() : ""},
               {"source", source.generated ? "automatic" : (path ? "file" : "none")},
               {"content_hash", source.generated ? textHash(*source.generated) : (path ? contentHash(*path) : "")},
               {"strokes_in_file", sketched},
               {"lattice_pairing", file.latticeAlongNormals ? "normal" : "closest"},
               {"lattice_samples", file.latticeSamples},
               {"relax", file.relax},
               {"relax_conformal", file.relaxConformal ? json(*file.relaxConformal) : json(nullptr)},
               {"relax_injective", file.relaxInjective},
               {"stretch", file.stretch ? json(*file.stretch) : json(nullptr)},
               {"tunnel_loops", tunnelReport(tunnels)},
               {"strokes_after_crossing_splits", in.snapped.meshStrokes.size()},
               {"crossings", in.snapped.crossingCount},
               {"control_points", in.snapped.controlPoints.size()}};
  return in;
}

// The command line's map settings, and those the strokes file carries (which the command line
// may override; StrokeInput has the outcome).
PolycubeMapOptions mapOptionsOf(const BakeOptions& options, const StrokeInput& strokes) {
  PolycubeMapOptions mapOptions;
  mapOptions.levels = options.levels;
  mapOptions.capture = !options.noCapture;
  mapOptions.repairInCharts = !options.noChartRepair;
  mapOptions.smooth = options.smoothingIterations > 0;
  mapOptions.smoothing.maxIterations = options.smoothingIterations;
  mapOptions.smoothing.step = options.smoothingStep;
  mapOptions.relaxation.patchScaleBlend = options.relaxPatchScale;
  mapOptions.relaxation.coverageStiffness = options.relaxCoverage;
  mapOptions.latticeSamples = strokes.latticeSamples;
  mapOptions.latticeAlongNormals = strokes.latticeAlongNormals;
  mapOptions.relax = strokes.relax;
  mapOptions.discs.stretchIterations = strokes.stretch;
  mapOptions.relaxation.conformalBlend = strokes.relaxConformal;
  if (strokes.relaxInjective) mapOptions.relaxation = withBarrier(mapOptions.relaxation);
  return mapOptions;
}

json mapReport(const PolycubeMapOptions& options, const PolycubeMapResult& map) {
  return {
      {"levels", options.levels},
      {"relaxed", options.relax},
      {"stretch_iterations", options.discs.stretchIterations},  // the strokes file's or --stretch
      {"relax_conformal", options.relax ? json(options.relaxation.conformalBlend) : json(nullptr)},
      {"relax_coverage", options.relax ? json(options.relaxation.coverageStiffness) : json(nullptr)},
      {"relax_injective", options.relax ? json(options.relaxation.injective) : json(nullptr)},
      {"correspondences", map.defaultCorrespondences
                              ? "default: no strokes were given, so the polycube's lattice vertices were "
                                "paired with their nearest mesh vertices"
                              : "strokes"},
      {"samples", map.samples},
      {"capture_uncovered", map.capture.uncovered},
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
      {"relaxation_iterations", map.relaxation.iterations},
      {"relaxation_pinned_vertices", map.relaxation.pinned},
      {"relaxation_energy_before", map.relaxation.energyBefore},
      {"relaxation_energy_after", map.relaxation.energyAfter},
      {"relaxation_flips_before", map.relaxation.flipsBefore},  // on the relaxation's first grid
      {"relaxation_flips_after", map.relaxation.flipsAfter},    // on its last, before the carrying to S_n
      {"angle_distortion_before_smoothing", map.smoothing.angleBefore},
      {"angle_distortion_after_smoothing", map.smoothing.angleAfter},
      {"angle_distortion", map.metrics.angleDistortion},
      {"area_distortion", map.metrics.areaDistortion},
      {"flipped_elements", map.metrics.flippedElements},
      {"flipped_elements_unfolded", map.metrics.unfoldedFlipped},
      {"elements_unfolded_measured", map.metrics.unfoldedMeasured},
      {"elements", map.metrics.elements},
      {"hausdorff", map.metrics.hausdorff},
      {"hausdorff_mesh_to_grid", map.metrics.meshToGrid},
      {"hausdorff_grid_to_mesh", map.metrics.gridToMesh}};
}

// A morph target is named by its mesh file's stem.
std::string morphName(const MorphInput& input) { return input.meshPath.stem().string(); }

struct MorphState {
  MorphInput input;
  std::string name;
  LoadedMesh loaded;
  StrokeInput strokes;
  std::optional<PaintedSurface> painted;
  std::optional<SurfaceQuery> paintedQuery;  // over painted's surface
  json report;
};

// The painted weights must lie on the target's surface: a target vertex farther than this
// from them (relative to the mesh's diagonal) means another mesh was painted. Checked when the
// inputs are loaded, before any map is built.
constexpr double kMaxWeightsDistance = 0.01;

void checkPaintedCopy(const SurfaceQuery& query, const TriangleMesh& target, const std::string& name,
                      const std::filesystem::path& paintedPath, const std::filesystem::path& targetPath) {
  const double diagonal = boundingBox(target.positions).diagonal();
  double farthest = 0.0;
  for (const glm::dvec3& p : target.positions) farthest = std::max(farthest, query.closestPoint(p)->distance);
  if (farthest > kMaxWeightsDistance * diagonal)
    throw InputError("--morph-weights " + name + "=" + paintedPath.string() + ": the painted mesh lies up to " +
                     std::to_string(farthest / diagonal) + " of the diagonal away from " + targetPath.string() +
                     " (at most " + std::to_string(kMaxWeightsDistance) + "); paint a copy of that mesh, in its place");
}

// Fails before any work on morph inputs the asset could not hold.
void validateMorphInputs(const BakeOptions& options) {
  if (options.morphTargets.empty()) return;
  if (options.displacementAlongNormal)
    throw InputError("--displacement normal: morph targets (a second --mesh) need vector "
                     "displacement; leave out --displacement normal");
  if (options.morphTargets.size() > kMaxMorphTargets)
    throw InputError(std::to_string(options.morphTargets.size()) +
                     " morph target meshes given, an asset holds at most " +
                     std::to_string(kMaxMorphTargets) + "; give fewer --mesh");
  for (std::size_t i = 0; i < options.morphTargets.size(); ++i) {
    const MorphInput& input = options.morphTargets[i];
    const std::string name = morphName(input);
    if (name.empty() || name.size() > kMaxMorphTargetName)
      throw InputError(input.meshPath.string() + ": the morph target is named by the file's stem, "
                       "which must be 1 to " + std::to_string(kMaxMorphTargetName) + " bytes; rename the file");
    for (const char c : name)
      if (c == '=' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        throw InputError(input.meshPath.string() + ": the morph target name '" + name +
                         "' (the file's stem) holds '=' or a control character; rename the file");
    for (std::size_t k = 0; k < i; ++k)
      if (morphName(options.morphTargets[k]) == name)
        throw InputError(input.meshPath.string() + ": the morph target name '" + name +
                         "' (the file's stem) is used by " + options.morphTargets[k].meshPath.string() +
                         " too; rename one of the files");
  }
}

}  // namespace

std::filesystem::path automaticPolycubePath(const std::filesystem::path& asset) {
  return asset.parent_path() / (asset.stem().string() + ".polycube.json");
}

std::filesystem::path automaticStrokesPath(const std::filesystem::path& asset) {
  return asset.parent_path() / (asset.stem().string() + ".strokes.json");
}

namespace {

// The automatic polycube. Where it gives thin parts columns of their own, their strokes must
// cut M and the polycube the map is made on alike once the lattice samples are added (the
// segmentation says); where they do not, it is built again without the columns, with a
// warning, so that a zero-input bake (or a re-bake from what --polycube-only wrote) never fails
// on strokes the baker wrote itself.
AutoPolycube automaticPolycube(const BakeOptions& options, const TriangleMesh& mesh, int genus) {
  const SurfaceQuery meshQuery(mesh);
  AutoPolycubeOptions autoOptions;
  autoOptions.targetSquares = options.automaticBaseFaces;
  autoOptions.alignPrincipalAxes = options.automaticAlignPca;
  autoOptions.separateGluedParts = !options.automaticKeepGluedParts;
  autoOptions.simplifyTolerance = options.automaticSimplifyTolerance;
  // Empty when the thin parts' strokes segment M and P alike.
  const auto strokeProblem = [&](const AutoPolycube& built) -> std::string {
    try {
      const PolycubeSurface surface = buildPolycubeSurface(built.polycube, "automatic polycube");
      const TriangleMesh triangles = triangulate(surface.mesh);
      const AutoStrokes strokes = automaticStrokes(mesh, triangles, genus, built.polycube.rotation, built.thinPartLoops);
      const StrokeInput input =
          loadStrokeInput(options, {std::nullopt, &strokes.json}, mesh, triangles, genus, built.polycube);
      return segmentForMap(input.snapped, surface, mapOptionsOf(options, input)).inconsistency;
    } catch (const InputError& error) {
      return error.what();
    }
  };
  AutoPolycube result = buildAutomaticPolycube(mesh, meshQuery, genus, autoOptions);
  if (result.thinPartLoops.empty()) return result;
  const std::string problem = strokeProblem(result);
  if (problem.empty()) return result;
  const std::size_t parts = result.thinPartLoops.size();
  std::fprintf(stderr,
               "cubist-bake: warning: the automatic strokes around %zu thin part(s) do not cut the mesh and the polycube "
               "alike (%s); building the polycube without their columns\n",
               parts, problem.c_str());
  autoOptions.separateGluedParts = false;
  result = buildAutomaticPolycube(mesh, meshQuery, genus, autoOptions);
  result.thinPartsUnmatched = parts;
  return result;
}

// A map report's (mapReport) numbers the zero-input issue sets.
json mapNumbers(const json& m) {
  return {{"flipped_elements", m["flipped_elements"]}, {"hausdorff", m["hausdorff"]},
          {"angle_distortion", m["angle_distortion"]}, {"area_distortion", m["area_distortion"]}};
}

// Of two zero-input maps (their map reports), the one with fewer folds, then the one nearer M.
bool betterMap(const json& a, const json& b) {
  const json x = mapNumbers(a), y = mapNumbers(b);
  if (x["flipped_elements"] != y["flipped_elements"]) return x["flipped_elements"] < y["flipped_elements"];
  return x["hausdorff"].get<double>() < y["hausdorff"].get<double>();
}

// What of the simplified-map bar (BakeOptions::simplifiedMapBar) a map misses; empty if none.
std::string missesOfTheBar(const json& mapReport, const BakeOptions::SimplifiedMapBar& bar) {
  const json n = mapNumbers(mapReport);
  std::string misses;
  const auto miss = [&](bool missed, const std::string& what) {
    if (missed) misses += (misses.empty() ? "" : ", ") + what;
  };
  const auto number = [&](const char* key) { return n[key].get<double>(); };
  char text[96];
  std::snprintf(text, sizeof text, "%d folded grid triangles", n["flipped_elements"].get<int>());
  miss(n["flipped_elements"].get<int>() > 0, text);
  std::snprintf(text, sizeof text, "angle distortion %.3f over %.3f", number("angle_distortion"), bar.maxAngle);
  miss(number("angle_distortion") > bar.maxAngle, text);
  std::snprintf(text, sizeof text, "area distortion %.3f over %.3f", number("area_distortion"), bar.maxArea);
  miss(number("area_distortion") > bar.maxArea, text);
  std::snprintf(text, sizeof text, "distance %.4f over %.4f of the diagonal", number("hausdorff"), bar.maxHausdorff);
  miss(number("hausdorff") > bar.maxHausdorff, text);
  return misses;
}

// The map made on the voxelisation carried to each simplification in turn (most changed first)
// until one meets the bar (BakeOptions::simplifiedMapBar): where none does, none is kept, for
// fewer corners should never cost the map the voxelisation has. A polycube.json's own carrying
// (not automatic) is kept as it says. `tried`: each automatic try's numbers and what it missed.
struct CarriedChoice {
  std::optional<PolycubeMapResult> map;
  std::size_t kept = 0;  // into the simplifications, where `map` is
  json tried = json::array();
};

CarriedChoice carryToTheFirstWithinTheBar(const BakeOptions& options, bool automatic, const PolycubeMapOptions& mapOptions,
                                          const PolycubeMapResult& made, const SnappedStrokes& strokes,
                                          const Polycube& mapPolycube,
                                          const std::vector<SimplifiedPolycube>& simplifications,
                                          const std::vector<PolycubeSurface>& surfaces, StageTimer& timer) {
  CarriedChoice choice;
  for (std::size_t i = 0; i < simplifications.size(); ++i) {
    PolycubeMapResult carried =
        carryPolycubeMap(made, strokes, mapPolycube, simplifications[i].polycube, surfaces[i], mapOptions, &timer);
    std::string misses;
    if (automatic) {
      const json numbers = mapReport(mapOptions, carried);
      misses = missesOfTheBar(numbers, options.simplifiedMapBar);
      json entry = mapNumbers(numbers);
      entry["tolerance"] = simplifications[i].tolerance;
      entry["missed"] = misses;
      choice.tried.push_back(entry);
    }
    if (misses.empty()) {
      choice.map = std::move(carried);
      choice.kept = i;
      return choice;
    }
    std::fprintf(stderr,
                 "cubist-bake: warning: the map carried to the polycube simplified at tolerance %g misses the bar "
                 "(%s); %s\n",
                 simplifications[i].tolerance, misses.c_str(),
                 i + 1 < simplifications.size() ? "trying a lighter simplification"
                                                : "keeping the unsimplified polycube and its map");
  }
  return choice;
}

// What a bake made, before the asset, its report and the automatic inputs are written.
struct BakeOutcome {
  bool written = false;  // --polycube-only or --check-inputs-only: their files are written
  Asset asset;
  json report;
  std::vector<std::pair<std::filesystem::path, std::string>> generatedFiles;
};

BakeOutcome bakeInMemory(const BakeOptions& options) {
  checkOutputFolder(options.outputPath, "-o");
  checkOutputFolder(options.reportPath, "--report");
  StageTimer timer(options.showProgress);
  json report = {{"format", "cubist-report"}, {"version", 1}};

  validateMorphInputs(options);
  if (options.polycubePath.empty()) {
    if (options.strokesPath)
      throw InputError("--strokes needs the --polycube its strokes were drawn on; give both, or neither for "
                       "an automatic polycube");
    if (!options.morphTargets.empty())
      throw InputError("morph targets (a second --mesh) need a --polycube shared by all meshes; give one");
    if (options.outputPath.empty())
      throw InputError("an automatic polycube is written beside the asset; give -o");
    // Never over an artist's edits: a file there is most likely the last automatic one, edited.
    for (const std::filesystem::path& written : {automaticPolycubePath(options.outputPath), automaticStrokesPath(options.outputPath)})
      if (std::filesystem::exists(written))
        throw InputError(written.string() + " exists; bake with it (--polycube " +
                         automaticPolycubePath(options.outputPath).string() + " --strokes " +
                         automaticStrokesPath(options.outputPath).string() + "), or remove it for a new automatic polycube");
  } else if (options.polycubeOnly) {
    throw InputError("--polycube-only writes the automatic polycube; leave out --polycube");
  }
  timer.begin("load mesh");
  const LoadedMesh loaded = loadInputMesh(options, options.meshPath);
  timer.end();
  const MeshLoadReport& m = loaded.report;
  report["mesh"] = meshReport(options.meshPath, loaded);

  const bool automatic = options.polycubePath.empty();
  timer.begin(automatic ? "automatic polycube" : "load polycube");
  const AutoPolycube autoPolycube = automatic ? automaticPolycube(options, loaded.mesh, m.genus) : AutoPolycube{};
  const Polycube given = automatic ? Polycube{} : readPolycube(options.polycubePath);
  const std::string polycubeName = automatic ? "automatic polycube" : options.polycubePath.filename().string();
  // The map is made on the polycube as voxelised (or the unsimplified one a polycube.json names)
  // and carried to a simplified one (map_carry.h): the automatic polycube's simplifications, of
  // which the first whose carried map meets the bar is kept, or the polycube.json's own.
  const bool givenCarried = !automatic && hasUnsimplified(given);
  const Polycube mapPolycube = automatic ? autoPolycube.polycube : (givenCarried ? unsimplifiedPolycube(given) : given);
  const PolycubeSurface mapSurface = [&] {
    if (!givenCarried) return buildPolycubeSurface(mapPolycube, polycubeName);
    try {
      return buildPolycubeSurface(mapPolycube, polycubeName + "'s unsimplified polycube");
    } catch (const InputError& error) {
      throw InputError(std::string(error.what()) +
                       " (or remove \"unsimplified\" from the polycube.json to map its own cells directly)");
    }
  }();
  std::vector<SimplifiedPolycube> simplifications = autoPolycube.simplifications;
  if (givenCarried) simplifications.push_back({0.0, given, {}, 0, given.unsimplifiedAdd.size() + given.unsimplifiedRemove.size(), 0});
  std::vector<PolycubeSurface> simplifiedSurfaces;
  for (const SimplifiedPolycube& simplified : simplifications)
    simplifiedSurfaces.push_back(buildPolycubeSurface(simplified.polycube, polycubeName));
  timer.end();
  if (!automatic) {
    checkGenus(options, mapSurface, options.meshPath, m.genus);
    if (givenCarried) checkGenus(options, simplifiedSurfaces.front(), options.meshPath, m.genus);
  }
  // What the report says of the polycube kept (the first offered until the map decides).
  const auto describePolycube = [&](const Polycube& polycube, const PolycubeSurface& surface, const std::string& hash) {
    json& r = report["polycube"];
    r["content_hash"] = hash;
    r["cells"] = polycube.cells.size();
    r["squares"] = surface.squareAxis.size();
    r["base_split"] = polycube.baseSplit;
    r["genus"] = surface.genus;
    r.erase("map_made_on_unsimplified");
    if (hasUnsimplified(polycube))
      r["map_made_on_unsimplified"] = {{"cells", mapPolycube.cells.size()}, {"squares", mapSurface.squareAxis.size()}};
  };
  report["polycube"] = {{"path", automatic ? automaticPolycubePath(options.outputPath).string() : options.polycubePath.string()},
                        {"source", automatic ? "automatic" : "file"}};
  if (!automatic) describePolycube(given, givenCarried ? simplifiedSurfaces.front() : mapSurface, contentHash(options.polycubePath));
  else if (!simplifications.empty()) describePolycube(simplifications.front().polycube, simplifiedSurfaces.front(), textHash(simplifications.front().json));
  else describePolycube(mapPolycube, mapSurface, textHash(autoPolycube.json));
  if (automatic) {
    report["polycube"]["cell_size"] = mapPolycube.cellSize;
    report["polycube"]["target_squares"] = options.automaticBaseFaces;
    report["polycube"]["voxelisation_attempts"] = autoPolycube.attempts;
    report["polycube"]["align"] = options.automaticAlignPca ? "pca" : "none";
    report["polycube"]["thin_parts_separated"] = autoPolycube.thinPartLoops.size();
    report["polycube"]["thin_parts_unmatched"] = autoPolycube.thinPartsUnmatched;
    json offered = json::array();
    for (const SimplifiedPolycube& simplified : simplifications)
      offered.push_back({{"tolerance", simplified.tolerance},
                         {"cells_changed", simplified.cellsChanged},
                         {"irregularity_after", simplified.irregularity}});
    report["polycube"]["simplification"] = {{"tolerance", options.automaticSimplifyTolerance},
                                            {"irregularity_before", autoPolycube.irregularity},
                                            {"offered", offered}};
  }

  const TriangleMesh polycubeTriangles = triangulate(mapSurface.mesh);
  timer.begin("load strokes");
  const AutoStrokes autoStrokes = automatic ? automaticStrokes(loaded.mesh, polycubeTriangles, m.genus, mapPolycube.rotation, autoPolycube.thinPartLoops)
                : AutoStrokes{};
  const StrokeInput strokeInput =
      loadStrokeInput(options, {options.strokesPath, automatic ? &autoStrokes.json : nullptr}, loaded.mesh,
                      polycubeTriangles, m.genus, mapPolycube);
  const SnappedStrokes& strokes = strokeInput.snapped;
  const std::string& strokesName = strokeInput.name;
  timer.end();
  report["strokes"] = strokeInput.report;

  // Morph targets' inputs are checked as the first mesh's are, before any map is built.
  std::vector<MorphState> morphs;
  for (const MorphInput& input : options.morphTargets) {
    timer.begin("load morph target");
    MorphState& state = morphs.emplace_back(MorphState{
        input, morphName(input), loadInputMesh(options, input.meshPath), {}, std::nullopt, std::nullopt, {}});
    if (input.weightsPath) {
      state.painted = loadPaintedSurface(*input.weightsPath);
      state.paintedQuery.emplace(state.painted->mesh);
      checkPaintedCopy(*state.paintedQuery, state.loaded.mesh, state.name, *input.weightsPath, input.meshPath);
    }
    checkGenus(options, mapSurface, input.meshPath, state.loaded.report.genus);
    state.strokes = loadStrokeInput(options, {input.strokesPath, nullptr}, state.loaded.mesh, polycubeTriangles,
                                    state.loaded.report.genus, mapPolycube);
    state.report = {{"name", state.name},
                    {"mesh", meshReport(input.meshPath, state.loaded)},
                    {"strokes", state.strokes.report}};
    timer.end();
  }

  std::vector<std::pair<std::filesystem::path, std::string>> generatedFiles =
      automatic ? std::vector<std::pair<std::filesystem::path, std::string>>{
                      // --polycube-only writes the most simplified, unchecked: no map is made
                      {automaticPolycubePath(options.outputPath),
                       simplifications.empty() ? autoPolycube.json : simplifications.front().json},
                      {automaticStrokesPath(options.outputPath), autoStrokes.json}}
                : std::vector<std::pair<std::filesystem::path, std::string>>{};
  if (options.polycubeOnly) {
    report["stages_not_built"] = {"(--polycube-only: the polycube and strokes were written)"};
    writeGeneratedFiles(generatedFiles);
    if (options.reportPath) writeFileAtomically(*options.reportPath, report.dump(2) + "\n");
    return {true, {}, {}, {}};
  }
  if (options.checkInputsOnly) {
    if (!morphs.empty()) {
      report["morph_targets"] = json::array();
      for (const MorphState& state : morphs) report["morph_targets"].push_back(state.report);
    }
    report["stages_not_built"] = {"(inputs were only checked)"};
    if (options.reportPath) writeFileAtomically(*options.reportPath, report.dump(2) + "\n");
    return {true, {}, {}, {}};
  }

  PolycubeMapOptions mapOptions = mapOptionsOf(options, strokeInput);
  mapOptions.debugDir = options.debugDir;
  const PolycubeMapResult unsimplifiedMap =
      buildPolycubeMap(strokes, mapPolycube, mapSurface, mapOptions, strokesName, &timer);
  const CarriedChoice choice = carryToTheFirstWithinTheBar(options, automatic, mapOptions, unsimplifiedMap, strokes,
                                                           mapPolycube, simplifications, simplifiedSurfaces, timer);
  const std::optional<PolycubeMapResult>& carriedMap = choice.map;
  const std::size_t kept = choice.kept;
  const json& tried = choice.tried;
  const bool simplified = carriedMap.has_value();
  if (automatic) {
    json& simplification = report["polycube"]["simplification"];
    simplification["tried"] = tried;
    simplification["dropped"] = !simplifications.empty() && !simplified;
    simplification["kept_tolerance"] = simplified ? json(simplifications[kept].tolerance) : json(nullptr);
    simplification["cells_changed"] = simplified ? simplifications[kept].cellsChanged : 0;
    simplification["irregularity_after"] = simplified ? simplifications[kept].irregularity : autoPolycube.irregularity;
    const std::string& keptJson = simplified ? simplifications[kept].json : autoPolycube.json;
    generatedFiles[0].second = keptJson;
    describePolycube(simplified ? simplifications[kept].polycube : mapPolycube,
                     simplified ? simplifiedSurfaces[kept] : mapSurface, textHash(keptJson));
  }
  const PolycubeMapResult& map = simplified ? *carriedMap : unsimplifiedMap;
  if (simplified && options.debugDir) writeDebugGrid(*options.debugDir, map, strokes);
  const PolycubeSurface& keptSurface = simplified ? simplifiedSurfaces[kept] : mapSurface;
  report["polycube_map"] = mapReport(mapOptions, map);
  if (simplified) {
    report["polycube_map"]["carried_vertices"] = map.carriedVertices;
    report["polycube_map"]["filled_vertices"] = map.filledVertices;
  }
  if (map.untangle.skipped)  // the bake goes on: its report and asset show the folded map
    std::fprintf(stderr,
                 "cubist-bake: warning: %s: the map folds %zu grid triangles, too many to untangle (over %zu); "
                 "add strokes where the mesh's parts meet, or \"lattice_samples\": true\n",
                 strokesName.c_str(), map.untangle.flipsBefore, mapOptions.untangling.maxFolds);
  if (options.exportGrid) writeObj(*options.exportGrid, mappedGrid(map.grid, map.map));

  timer.begin("base mesh");
  const BaseFitResult fit =
      fitBaseMesh(keptSurface.mesh, map.grid.vertexBaseFace, map.grid.vertexUv, map.map.position);
  Asset asset = assetFromBaseMesh(fit.base, keptSurface);
  timer.end();
  json base = valenceSummary(keptSurface.mesh);
  base["faces"] = keptSurface.mesh.quads.size();
  base["vertices"] = keptSurface.mesh.positions.size();
  base["source"] = "reverse subdivision: Catmull-Clark limit least-squares fitted to S_n";
  base["fit_samples"] = fit.samples;
  base["fit_rms_residual"] = fit.rmsResidual;
  base["fit_max_residual"] = fit.maxResidual;
  report["base_mesh"] = base;
  if (options.exportBase) writeObj(*options.exportBase, fit.base);

  if (options.tileSize != 0 && (options.tileSize & (options.tileSize - 1)) != 0)
    throw InputError("--tile " + std::to_string(options.tileSize) +
                     " is not a power of two; choose 8, 16, 32, ...");
  DisplacementStageOptions displacementOptions;
  displacementOptions.bake.tileSize = uint32_t(options.tileSize);
  displacementOptions.bake.mode =
      options.displacementAlongNormal ? DisplacementMode::Normal : DisplacementMode::Vector;
  displacementOptions.exportDense = options.exportDense;
  displacementOptions.exportTextures = options.exportTextures;
  const DisplacementStageReport disp =
      runDisplacementStage(asset, strokes.mesh, map.grid, map.map, displacementOptions, &timer);
  report["displacement"] = {
      {"mode", options.displacementAlongNormal ? "normal" : "vector"},
      {"tile_size", disp.tileSize},
      {"tile_levels", disp.tileLevels},
      {"layer_size", disp.layerSize},
      {"layers", disp.layers},
      {"texture_levels", disp.textureLevels},
      {"texels", disp.texels},
      {"fallback_texels", disp.fallbackTexels},
      {"fallback_share", disp.fallbackShare},
      {"texels_per_second", disp.texelsPerSecond},
      {"acc_to_limit_max", disp.accLimitMax},
      {"acc_to_limit_rms", disp.accLimitRms},
      {"acc_to_limit_samples", disp.accLimitSamples},
      {"dense_vertices", disp.denseVertices},
      {"dense_quads", disp.denseQuads},
      {"dense_open_edges", disp.denseOpenEdges},
      {"hausdorff", disp.hausdorff},
      {"hausdorff_mesh_to_dense", disp.meshToDense},
      {"hausdorff_dense_to_mesh", disp.denseToMesh},
      {"hausdorff_grid", map.metrics.hausdorff},
      {"texture_bytes", disp.displacementBytes},
      {"dense_mesh_bytes", disp.denseMeshBytes}};

  // The morph targets: each mesh's own map on the same polycube and levels, its
  // displacement taken on the first mesh's S_0 and tiles (addMorphTarget).
  if (!morphs.empty()) {
    json targets = json::array();
    for (MorphState& state : morphs) {
      const PolycubeMapOptions morphOptions = mapOptionsOf(options, state.strokes);
      // Morph targets come with a polycube.json, whose carrying is never dropped.
      const PolycubeMapResult madeMap =
          buildPolycubeMap(state.strokes.snapped, mapPolycube, mapSurface, morphOptions, state.strokes.name, &timer);
      const PolycubeMapResult morphMap =
          simplified ? carryPolycubeMap(madeMap, state.strokes.snapped, mapPolycube, simplifications[kept].polycube,
                                        keptSurface, morphOptions, &timer)
                     : madeMap;
      timer.begin("morph target displacement");
      const std::optional<PaintedWeights> painted =
          state.painted ? std::optional<PaintedWeights>(PaintedWeights{*state.painted, *state.paintedQuery}) : std::nullopt;
      const MorphTargetReport added = addMorphTarget(asset, state.name, state.strokes.snapped.mesh, morphMap.grid,
                                                     morphMap.map, painted ? &*painted : nullptr);
      timer.end();
      state.report["polycube_map"] = mapReport(morphOptions, morphMap);
      state.report["largest_offset"] = added.largestOffset;
      if (state.painted)
        state.report["weights"] = {{"file", state.input.weightsPath->string()},
                                   {"content_hash", contentHash(*state.input.weightsPath)},
                                   {"farthest_texel", added.weightsDistance},
                                   {"mean", added.meanWeight}};
      targets.push_back(state.report);
    }
    report["morph_targets"] = targets;
  }

  if (options.debugDir) {
    timer.begin("debug output");
    writeDebugOutput(*options.debugDir, loaded.mesh, mapSurface.mesh, &strokes);  // the strokes' polycube
    timer.end();
  }

  json stages = json::array();
  for (const StageRecord& r : timer.records())
    stages.push_back({{"name", r.name}, {"seconds", r.seconds}, {"peak_memory_mib", r.peakMemoryMiB}});
  report["stages"] = stages;
  report["total_seconds"] = timer.totalSeconds();

  asset.metadataJson = json{{"generator", "cubist-bake"},
                            {"inputs",
                             {{"mesh", report["mesh"]["content_hash"]},
                              {"polycube", report["polycube"]["content_hash"]},
                              {"strokes", report["strokes"]["content_hash"]}}},
                            {"settings",
                             {{"fill_holes", options.fillHoles},
                              {"largest_component", options.largestComponent},
                              {"snap_tolerance", options.snapToleranceFraction},
                              {"levels", options.levels},
                              {"smoothing_iterations", options.smoothingIterations},
                              {"stretch_iterations", strokeInput.stretch},
                              {"relax", strokeInput.relax},
                              {"relax_conformal", strokeInput.relax ? json(strokeInput.relaxConformal) : json(nullptr)},
                              {"relax_coverage", strokeInput.relax ? json(options.relaxCoverage) : json(nullptr)},
                              {"relax_injective", strokeInput.relax ? json(strokeInput.relaxInjective) : json(nullptr)},
                              {"tile_size", disp.tileSize},
                              {"displacement", options.displacementAlongNormal ? "normal" : "vector"}}},
                            {"base_mesh", base}}
                           .dump();
  if (!morphs.empty()) {
    json metadata = json::parse(asset.metadataJson);
    json targets = json::array();
    for (const MorphState& state : morphs) {
      json target = {{"name", state.name},
                     {"mesh", state.report["mesh"]["content_hash"]},
                     {"strokes", state.report["strokes"]["content_hash"]}};
      if (state.painted) target["weights"] = state.report["weights"]["content_hash"];
      targets.push_back(target);
    }
    metadata["morph_targets"] = targets;
    asset.metadataJson = metadata.dump();
  }
  return {false, std::move(asset), std::move(report), generatedFiles};
}

// Extra files (debug output, exports) are written by every bake, so a second bake to compare
// with would overwrite the first one's.
bool asksForExtraFiles(const BakeOptions& options) {
  return options.debugDir || options.exportGrid || options.exportBase || options.exportDense || options.exportTextures;
}

// Thin parts' columns cover parts the map would leave bare, but a column can also leave the
// map folded (the cow at 490 squares: angle 22). Where it is folded, the bake without them is
// made too and the better map kept, with its polycube.json and strokes.json (so that a re-bake
// from them is still the same).
BakeOutcome bakeComparingThinPartColumns(const BakeOptions& options) {
  BakeOutcome outcome = bakeInMemory(options);
  if (outcome.written) return outcome;
  if (outcome.report["polycube"].value("thin_parts_separated", 0) > 0 &&
      outcome.report["polycube_map"]["flipped_elements"].get<int>() > 0 && !asksForExtraFiles(options)) {
    std::fprintf(stderr,
                 "cubist-bake: the map with the thin parts' columns folds %d grid triangles; baking without "
                 "them to compare\n",
                 outcome.report["polycube_map"]["flipped_elements"].get<int>());
    BakeOptions without = options;
    without.automaticKeepGluedParts = true;
    BakeOutcome other = bakeInMemory(without);
    const json withColumns = mapNumbers(outcome.report["polycube_map"]),
               withoutColumns = mapNumbers(other.report["polycube_map"]);
    if (betterMap(other.report["polycube_map"], outcome.report["polycube_map"])) outcome = std::move(other);
    outcome.report["polycube"]["thin_part_columns_compared"] = {{"with", withColumns}, {"without", withoutColumns}};
  }
  return outcome;
}

}  // namespace

void runBake(const BakeOptions& options) {
  BakeOutcome outcome = bakeComparingThinPartColumns(options);
  if (outcome.written) return;
  writeGeneratedFiles(outcome.generatedFiles);
  try {
    writeOutputs(options, outcome.asset, outcome.report);
  } catch (...) {
    std::error_code ignored;
    for (const auto& [path, text] : outcome.generatedFiles) std::filesystem::remove(path, ignored);
    throw;
  }
}

}  // namespace cubist
