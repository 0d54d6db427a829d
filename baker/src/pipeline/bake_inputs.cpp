// The bake's inputs loaded and checked (bake_inputs.h).
#include "cubist/baker/pipeline/bake_inputs.h"

#include <xxhash.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>

#include <glm/common.hpp>

#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/strokes/tunnel_loops.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// The painted weights must lie on the target's surface: a target vertex farther than this
// from them (relative to the mesh's diagonal) means another mesh was painted.
constexpr double kMaxWeightsDistance = 0.01;

void checkPaintedCopy(const PaintedSurface& painted, const TriangleMesh& target, const std::string& name,
                      const std::filesystem::path& paintedPath, const std::filesystem::path& targetPath) {
  const SurfaceQuery query(painted.mesh);
  const double diagonal = boundingBox(target.positions).diagonal();
  double farthest = 0.0;
  for (const glm::dvec3& p : target.positions) farthest = std::max(farthest, query.closestPoint(p)->distance);
  if (farthest > kMaxWeightsDistance * diagonal)
    throw InputError("--morph-weights " + name + "=" + paintedPath.string() + ": the painted mesh lies up to " +
                     std::to_string(farthest / diagonal) + " of the diagonal away from " + targetPath.string() +
                     " (at most " + std::to_string(kMaxWeightsDistance) + "); paint a copy of that mesh, in its place");
}

}  // namespace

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

void checkGenus(const BakeSettings& settings, const PolycubeSurface& surface, const std::filesystem::path& meshPath,
                  int genus) {
  if (surface.genus != genus)
    throw InputError(settings.polycubePath->string() + ": the polycube has genus " + std::to_string(surface.genus) +
                     " but the mesh " + meshPath.filename().string() + " has genus " + std::to_string(genus) +
                     "; add or remove tunnels in the polycube so the two genera match");
}

MeshStage loadMeshStage(const BakeSettings& settings, const std::filesystem::path& path) {
  return {path, contentHash(path),
          loadMesh(path, {.fillHoles = settings.fillHoles,
                          .largestComponent = settings.largestComponent,
                          .repair = settings.repair})};
}

StrokeStage loadStrokeStage(const BakeSettings& settings, const StrokeSource& source, const TriangleMesh& mesh,
                            const TriangleMesh& polycubeTriangles, int genus) {
  StrokeStage stage;
  stage.path = source.generated ? std::nullopt : source.path;
  stage.source = source.generated ? StrokeStage::Source::Automatic
                                  : (source.path ? StrokeStage::Source::File : StrokeStage::Source::None);
  stage.name = source.generated ? std::string("automatic strokes")
                                : (source.path ? source.path->filename().string() : std::string("default strokes"));
  stage.file = source.generated ? parseStrokes(*source.generated, "automatic strokes")
                                : (source.path ? readStrokes(*source.path) : StrokeFile{});
  stage.contentHash = source.generated ? textHash(*source.generated) : (source.path ? contentHash(*source.path) : "");
  stage.sketched = stage.file.strokes.size();
  TunnelStrokeOptions tunnelOptions;
  tunnelOptions.snapToleranceFraction = settings.snapToleranceFraction;
  tunnelOptions.loops.controlPointsGiven = source.generated == nullptr;
  stage.tunnels = addTunnelStrokes(stage.file, mesh, polycubeTriangles, genus, stage.name, tunnelOptions);
  stage.snappedStrokes = std::make_shared<const SnappedStrokes>(snapStrokes(
      stage.file, mesh, polycubeTriangles, {.snapToleranceFraction = settings.snapToleranceFraction}, stage.name));
  return stage;
}

StrokeStage loadSketchedStrokeStage(const BakeSettings& settings, StrokeFile file, const std::string& name,
                                    const TriangleMesh& mesh, const TriangleMesh& polycubeTriangles, int genus) {
  StrokeStage stage;
  stage.source = StrokeStage::Source::File;
  stage.name = name;
  stage.file = std::move(file);
  stage.sketched = stage.file.strokes.size();
  TunnelStrokeOptions tunnelOptions;
  tunnelOptions.snapToleranceFraction = settings.snapToleranceFraction;
  tunnelOptions.loops.controlPointsGiven = true;
  stage.tunnels = addTunnelStrokes(stage.file, mesh, polycubeTriangles, genus, stage.name, tunnelOptions);
  stage.snappedStrokes = std::make_shared<const SnappedStrokes>(snapStrokes(
      stage.file, mesh, polycubeTriangles, {.snapToleranceFraction = settings.snapToleranceFraction}, stage.name));
  return stage;
}

MorphStage loadMorphStage(const BakeSettings& settings, const MorphInput& input, const PolycubeStage& polycube,
                          const TriangleMesh& polycubeTriangles) {
  MorphStage morph;
  morph.input = input;
  morph.name = morphTargetName(input);
  morph.mesh = loadMeshStage(settings, input.meshPath);
  const TriangleMesh& mesh = morph.mesh.loaded.mesh;
  if (input.weightsPath) {
    morph.painted = loadPaintedSurface(*input.weightsPath);
    checkPaintedCopy(*morph.painted, mesh, morph.name, *input.weightsPath, input.meshPath);
    morph.weightsHash = contentHash(*input.weightsPath);
  }
  checkGenus(settings, polycube.mapSurface, input.meshPath, morph.mesh.loaded.report.genus);
  morph.strokes = loadStrokeStage(settings, {input.strokesPath, nullptr}, mesh, polycubeTriangles,
                                  morph.mesh.loaded.report.genus);
  morph.mapOptions = mapOptionsFor(settings, polycube.mapPolycube);
  return morph;
}

PolycubeMapOptions mapOptionsFor(const BakeSettings& settings, const Polycube& mapPolycube) {
  PolycubeMapOptions options;
  options.levels = settings.levels;
  options.capture = settings.ablations.capture;
  options.repairInCharts = settings.ablations.chartRepair;
  options.relax = settings.ablations.relax;
  if (mapPolycube.automatic) {
    options.latticeSamples = true;
    options.latticeAlongNormals = true;
  } else {
    options.discs.stretchIterations = kHandMadeStretchIterations;
    options.relaxation = withBarrier(options.relaxation);
  }
  return options;
}

}  // namespace cubist
