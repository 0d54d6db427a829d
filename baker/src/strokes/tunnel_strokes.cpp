// The tunnel loops as strokes: control points snapped to vertices, loops found, appended.
#include <glm/geometric.hpp>

#include "cubist/baker/strokes/tunnel_loops.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

uint32_t nearestVertex(const TriangleMesh& surface, const glm::dvec3& p, double tolerance, const std::string& what,
                       const std::string& source) {
  uint32_t best = 0;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (uint32_t v = 0; v < surface.positions.size(); ++v)
    if (const double d = glm::length(surface.positions[v] - p); d < bestDistance) {
      bestDistance = d;
      best = v;
    }
  // The nearest vertex is at most one edge farther than the surface itself; a point that far
  // from every vertex is off the surface for any tolerance the strokes accept.
  if (bestDistance > tolerance)
    throw InputError(source + ": " + what + " is " + std::to_string(bestDistance) +
                     " from the nearest vertex, more than the snap tolerance " + std::to_string(tolerance) +
                     "; put it on the surface (or raise --snap-tolerance)");
  return best;
}

}  // namespace

std::vector<TunnelLoopPair> addTunnelStrokes(StrokeFile& file, const TriangleMesh& mesh,
                                             const TriangleMesh& polycubeTriangles, int genus,
                                             const std::string& source, const TunnelStrokeOptions& options) {
  if (genus <= 0) return {};
  if (file.controlPoints.size() != 2)
    throw InputError(source + ": the mesh has genus " + std::to_string(genus) +
                     ", so the tunnels are found from a harmonic field between two control points; add "
                     "\"control_points\": [{\"mesh\": [x,y,z], \"polycube\": [x,y,z]}, {...}] with the two "
                     "points at opposite ends of the shape, on both surfaces");
  const TriangleMesh polycube = refineTriangles(polycubeTriangles, options.polycubeRefinement);
  const double meshTolerance = options.snapToleranceFraction * boundingBox(mesh.positions).diagonal();
  const double polycubeTolerance = options.snapToleranceFraction * boundingBox(polycube.positions).diagonal();
  TunnelLoopInput onMesh{&mesh, 0, 0}, onPolycube{&polycube, 0, 0};
  for (int c = 0; c < 2; ++c) {
    const std::string what = "control point " + std::to_string(c + 1);
    const StrokeControlPoint& cp = file.controlPoints[std::size_t(c)];
    (c == 0 ? onMesh.source : onMesh.sink) = nearestVertex(mesh, cp.mesh, meshTolerance, what + " on the mesh", source);
    (c == 0 ? onPolycube.source : onPolycube.sink) =
        nearestVertex(polycube, cp.polycube, polycubeTolerance, what + " on the polycube", source);
  }
  if (onMesh.source == onMesh.sink || onPolycube.source == onPolycube.sink)
    throw InputError(source + ": the two control points land on the same vertex of the " +
                     (onMesh.source == onMesh.sink ? "mesh" : "polycube") +
                     "; put them at opposite ends of the shape");
  std::vector<TunnelLoopPair> loops = findTunnelLoops(onMesh, onPolycube, genus, options.loops);
  for (std::size_t t = 0; t < loops.size(); ++t) {
    StrokeSpec spec;
    spec.name = "tunnel-" + std::to_string(t + 1);
    spec.closed = true;
    spec.generated = true;
    spec.meshPoints = loopStrokePoints(loops[t].mesh, options.loops.pointsPerLoop);
    spec.polycubePoints = loopStrokePoints(loops[t].polycube, options.loops.pointsPerLoop);
    file.strokes.push_back(std::move(spec));
  }
  return loops;
}

}  // namespace cubist
