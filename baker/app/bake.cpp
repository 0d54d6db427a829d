#include "cubist/baker/bake.h"

#include <xxhash.h>

#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <system_error>

#include "cubist/baker/debug_output.h"
#include "cubist/baker/mesh_input.h"
#include "cubist/baker/stage_timer.h"
#include "cubist/baker/strokes.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {
namespace {

using nlohmann::json;

std::string contentHash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  char text[17];
  std::snprintf(text, sizeof text, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits(bytes.data(), bytes.size())));
  return std::string("xxh3:") + text;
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

Asset assetFromPolycubeSurface(const PolycubeSurface& surface) {
  Asset asset;
  asset.base.positions.reserve(surface.mesh.positions.size());
  for (const glm::dvec3& p : surface.mesh.positions) asset.base.positions.emplace_back(p);
  asset.base.quads = surface.mesh.quads;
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

}  // namespace

void runBake(const BakeOptions& options) {
  StageTimer timer(options.showProgress);
  json report = {{"format", "cubist-report"}, {"version", 1}};

  timer.begin("load mesh");
  const LoadedMesh loaded =
      loadMesh(options.meshPath, {.fillHoles = options.fillHoles,
                                  .largestComponent = options.largestComponent});
  timer.end();
  const MeshLoadReport& m = loaded.report;
  report["mesh"] = {{"path", options.meshPath.string()},
                    {"content_hash", contentHash(options.meshPath)},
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

  timer.begin("load polycube");
  const Polycube polycube = readPolycube(options.polycubePath);
  const PolycubeSurface surface =
      buildPolycubeSurface(polycube, options.polycubePath.filename().string());
  timer.end();
  if (surface.genus != m.genus) {
    throw InputError(options.polycubePath.string() + ": the polycube has genus " +
                     std::to_string(surface.genus) + " but the mesh " +
                     options.meshPath.filename().string() + " has genus " +
                     std::to_string(m.genus) +
                     "; add or remove tunnels in the polycube so the two genera match");
  }
  report["polycube"] = {{"path", options.polycubePath.string()},
                        {"content_hash", contentHash(options.polycubePath)},
                        {"cells", polycube.cells.size()},
                        {"squares", surface.squareAxis.size()},
                        {"base_split", polycube.baseSplit},
                        {"genus", surface.genus}};

  const TriangleMesh polycubeTriangles = triangulate(surface.mesh);
  std::optional<SnappedStrokes> strokes;
  if (options.strokesPath) {
    timer.begin("load strokes");
    const StrokeFile file = readStrokes(*options.strokesPath);
    strokes = snapStrokes(file, loaded.mesh, polycubeTriangles,
                          {.snapToleranceFraction = options.snapToleranceFraction},
                          options.strokesPath->filename().string());
    timer.end();
    report["strokes"] = {{"path", options.strokesPath->string()},
                         {"content_hash", contentHash(*options.strokesPath)},
                         {"strokes_in_file", file.strokes.size()},
                         {"strokes_after_crossing_splits", strokes->meshStrokes.size()},
                         {"crossings", strokes->crossingCount},
                         {"control_points", strokes->controlPoints.size()}};
  }

  timer.begin("base mesh");
  Asset asset = assetFromPolycubeSurface(surface);
  timer.end();
  json base = valenceSummary(surface.mesh);
  base["faces"] = surface.mesh.quads.size();
  base["vertices"] = surface.mesh.positions.size();
  base["source"] = "polycube surface (the polycube map, reverse subdivision and displacement "
                   "stages are not built yet)";
  report["base_mesh"] = base;
  report["stages_not_built"] = {"polycube map", "global smoothing", "metrics",
                                "reverse subdivision", "displacement"};

  if (options.debugDir) {
    timer.begin("debug output");
    writeDebugOutput(*options.debugDir, loaded.mesh, surface.mesh,
                     strokes ? &*strokes : nullptr);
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
                              {"strokes", strokes ? report["strokes"]["content_hash"] : json()}}},
                            {"settings",
                             {{"fill_holes", options.fillHoles},
                              {"largest_component", options.largestComponent},
                              {"snap_tolerance", options.snapToleranceFraction}}},
                            {"base_mesh", base}}
                           .dump();
  writeOutputs(options, asset, report);
}

}  // namespace cubist
