#include "cubist/baker/strokes/tunnel_loops.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>

#include <glm/geometric.hpp>

#include "cubist/engine/error.h"
#include "cubist/baker/common/dirichlet_system.h"

namespace cubist {
namespace {

double cotangent(const glm::dvec3& apex, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 u = a - apex, v = b - apex;
  const double sine = glm::length(glm::cross(u, v));
  return sine > 0.0 ? glm::dot(u, v) / sine : 0.0;
}

}  // namespace

std::vector<double> harmonicField(const TriangleMesh& mesh, uint32_t source, uint32_t sink) {
  CUBIST_ASSERT(source != sink, "the harmonic field needs two different control vertices");
  const std::size_t n = mesh.positions.size();
  // Unknowns are the vertices other than the two fixed ones.
  std::vector<int> unknown(n, -1);
  int count = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (v != source && v != sink) unknown[v] = count++;
  detail::DirichletSystem dirichlet(count, 1);
  const auto couple = [&](uint32_t a, uint32_t b, double w) {
    // Row a of L f = 0 with L the cotangent Laplacian (weight w between a and b).
    if (unknown[a] < 0) return;
    dirichlet.add(unknown[a], unknown[a], w);
    if (unknown[b] >= 0) dirichlet.add(unknown[a], unknown[b], -w);
    else if (b == sink) dirichlet.moveToRhs(unknown[a], -w, 1.0);  // f(sink) = 1, f(source) = 0
  };
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = t[(c + 1) % 3], b = t[(c + 2) % 3];
      const double w = 0.5 * cotangent(mesh.positions[t[c]], mesh.positions[a], mesh.positions[b]);
      couple(a, b, w);
      couple(b, a, w);
    }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(dirichlet.matrix());
  CUBIST_ASSERT(solver.info() == Eigen::Success, "the harmonic field's system did not factor");
  const Eigen::VectorXd x = solver.solve(dirichlet.rhs().col(0));
  std::vector<double> field(n);
  for (std::size_t v = 0; v < n; ++v) field[v] = unknown[v] >= 0 ? x[unknown[v]] : (v == sink ? 1.0 : 0.0);
  return field;
}

std::vector<glm::dvec3> loopStrokePoints(const LevelContour& loop, int count) {
  const std::vector<glm::dvec3>& p = loop.points;
  const std::size_t n = p.size();
  CUBIST_ASSERT(n >= 3 && count >= 3, "a loop stroke needs at least three points");
  const glm::dvec3 oblique = glm::normalize(glm::dvec3(0.31, 0.53, 0.79));
  std::size_t start = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (glm::dot(p[i], oblique) > glm::dot(p[start], oblique)) start = i;
  std::vector<glm::dvec3> out;
  const double step = loop.length / double(count);
  double walked = 0.0, nextAt = 0.0;
  for (std::size_t i = 0; i < n && int(out.size()) < count; ++i) {
    const glm::dvec3& a = p[(start + i) % n];
    const glm::dvec3& b = p[(start + i + 1) % n];
    const double l = glm::length(b - a);
    while (nextAt <= walked + l && int(out.size()) < count) {
      out.push_back(l > 0.0 ? a + (nextAt - walked) / l * (b - a) : a);
      nextAt += step;
    }
    walked += l;
  }
  return out;
}

LoopAlignment LoopAlignment::between(const std::vector<glm::dvec3>& polycube, const std::vector<glm::dvec3>& mesh) {
  const BoundingBox p = boundingBox(polycube), m = boundingBox(mesh);
  LoopAlignment a;
  a.polycubeMin = p.min;
  a.meshMin = m.min;
  for (int axis = 0; axis < 3; ++axis) {
    const double extent = p.max[axis] - p.min[axis];
    a.scale[axis] = extent > 0.0 ? (m.max[axis] - m.min[axis]) / extent : 1.0;
  }
  return a;
}

double loopDistance(const LevelContour& meshLoop, const LevelContour& polycubeLoop, const LoopAlignment& alignment) {
  const double radii = std::abs(meshLoop.length - alignment.lengthScale() * polycubeLoop.length) / (2.0 * std::numbers::pi);
  return glm::length(meshLoop.centroid - alignment.apply(polycubeLoop.centroid)) + radii;
}

namespace {

std::string controlPointAdvice(bool given) {
  return given ? "move the control points in strokes.json (for example to the two ends of the shape's longest axis)"
               : "give two control points of your own: bake with --polycube-only, edit \"control_points\" in the "
                 "strokes.json it writes, then bake with --polycube and --strokes";
}

// P's loops in a fixed order: by field value, exact ties by centroid.
bool polycubeOrder(const LevelContour& a, const LevelContour& b) {
  if (a.level != b.level) return a.level < b.level;
  for (int axis = 0; axis < 3; ++axis)
    if (a.centroid[axis] != b.centroid[axis]) return a.centroid[axis] < b.centroid[axis];
  return false;
}

}  // namespace

void checkTunnelMatch(const std::vector<LevelContour>& meshLoops, const std::vector<LevelContour>& polycubeLoops,
                      const LoopAlignment& alignment, bool controlPointsGiven) {
  if (meshLoops.size() != polycubeLoops.size())
    throw InputError("the mesh shows " + std::to_string(meshLoops.size()) + " tunnels between the control points "
                     "but the polycube " + std::to_string(polycubeLoops.size()) +
                     "; give the polycube as many holes as the mesh has handles");
  const std::size_t n = meshLoops.size();
  const auto position = [](const glm::dvec3& p) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.3g, %.3g, %.3g)", p.x, p.y, p.z);
    return std::string(text);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double own = loopDistance(meshLoops[i], polycubeLoops[i], alignment);
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const bool meshNearerToOther = loopDistance(meshLoops[i], polycubeLoops[j], alignment) <= own;
      const bool polycubeNearerToOther = loopDistance(meshLoops[j], polycubeLoops[i], alignment) <= own;
      if (!meshNearerToOther && !polycubeNearerToOther) continue;
      const std::size_t other = j;
      throw InputError("tunnel " + std::to_string(i + 1) + " (the loop at " + position(meshLoops[i].centroid) +
                       " on the mesh, " + position(polycubeLoops[i].centroid) + " on the polycube) is nearer to tunnel " +
                       std::to_string(other + 1) + "'s loop on the " + (meshNearerToOther ? "polycube" : "mesh") +
                       " than to its own, so the tunnels of the mesh and the polycube do not match one to one by "
                       "place; make the polycube's holes lie where the mesh's are, or " +
                       controlPointAdvice(controlPointsGiven));
    }
  }
}

namespace {

LevelSetGraph graphShowingTunnels(const TriangleMesh& surface, const std::vector<double>& field, int genus,
                                  const TunnelLoopOptions& options, const std::string& side) {
  for (int levels = options.initialLevels;; levels *= 2) {
    LevelSetGraph graph(surface, field, levels);
    if (graph.cycleCount() == genus) return graph;
    if (graph.cycleCount() > genus || levels * 2 > options.maxLevels)
      throw InputError("the harmonic field between the " +
                       std::string(options.controlPointsGiven ? "control points" : "automatic control points") +
                       " shows " + std::to_string(graph.cycleCount()) + " tunnels on the " + side +
                       " but its genus is " + std::to_string(genus) + "; " +
                       (options.controlPointsGiven
                            ? std::string("move the control points so that every handle lies between them (for "
                                          "example to the two ends of the shape's longest axis)")
                            : controlPointAdvice(false) + ", with every handle between them"));
  }
}

double minLength(const LevelSetGraph& graph, const std::vector<uint32_t>& chain) {
  double best = std::numeric_limits<double>::infinity();
  for (uint32_t node : chain) best = std::min(best, graph.contour(node).length);
  return best;
}

bool centroidBefore(const LevelContour& a, const LevelContour& b, double tolerance) {
  for (int axis = 0; axis < 3; ++axis)
    if (std::abs(a.centroid[axis] - b.centroid[axis]) > tolerance) return a.centroid[axis] < b.centroid[axis];
  return false;
}

}  // namespace

std::vector<TunnelLoopPair> findTunnelLoops(const TunnelLoopInput& mesh, const TunnelLoopInput& polycube, int genus,
                                            const TunnelLoopOptions& options) {
  const std::vector<double> meshField = harmonicField(*mesh.surface, mesh.source, mesh.sink);
  const std::vector<double> polycubeField = harmonicField(*polycube.surface, polycube.source, polycube.sink);
  LevelSetGraph onMesh = graphShowingTunnels(*mesh.surface, meshField, genus, options, "mesh");
  LevelSetGraph onPolycube = graphShowingTunnels(*polycube.surface, polycubeField, genus, options, "polycube");
  const double polycubeDiagonal = boundingBox(polycube.surface->positions).diagonal();
  const LoopAlignment alignment = LoopAlignment::between(polycube.surface->positions, mesh.surface->positions);

  std::vector<LevelContour> meshLoops, polycubeLoops;
  for (int t = 0; t < genus; ++t) {
    // P: the chain with the shortest contour (ties by the middle contour's centroid).
    std::vector<std::vector<uint32_t>> chains = onPolycube.cuttableChains();
    CUBIST_ASSERT(!chains.empty(), "a graph with a cycle has a cuttable chain");
    std::vector<std::pair<double, LevelContour>> scored;
    for (const auto& chain : chains) scored.push_back({minLength(onPolycube, chain), onPolycube.contour(chain[chain.size() / 2])});
    std::size_t best = 0;
    for (std::size_t c = 1; c < chains.size(); ++c) {
      const double a = scored[c].first, b = scored[best].first;
      const bool shorter = a < b * (1.0 - 1e-3);
      const bool tied = !shorter && a <= b * (1.0 + 1e-3);
      if (shorter || (tied && centroidBefore(scored[c].second, scored[best].second, 1e-6 * polycubeDiagonal))) best = c;
    }
    onPolycube.cut(chains[best][chains[best].size() / 2]);
    polycubeLoops.push_back(scored[best].second);

    // M: the chain still on a cycle with a contour nearest to P's loop.
    const LevelContour& target = polycubeLoops.back();
    const std::vector<std::vector<uint32_t>> meshChains = onMesh.cuttableChains();
    CUBIST_ASSERT(!meshChains.empty(), "a graph with a cycle has a cuttable chain");
    std::size_t nearest = 0;
    double nearestCost = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < meshChains.size(); ++c)
      for (uint32_t node : meshChains[c])
        if (const double cost = loopDistance(onMesh.contour(node), target, alignment); cost < nearestCost) {
          nearestCost = cost;
          nearest = c;
        }
    const uint32_t cutNode = meshChains[nearest][meshChains[nearest].size() / 2];
    meshLoops.push_back(onMesh.contour(cutNode));
    onMesh.cut(cutNode);
  }
  checkTunnelMatch(meshLoops, polycubeLoops, alignment, options.controlPointsGiven);
  std::vector<std::size_t> order(polycubeLoops.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return polycubeOrder(polycubeLoops[a], polycubeLoops[b]); });
  std::vector<TunnelLoopPair> pairs;
  for (std::size_t i : order) pairs.push_back({meshLoops[i], polycubeLoops[i]});
  return pairs;
}

}  // namespace cubist
