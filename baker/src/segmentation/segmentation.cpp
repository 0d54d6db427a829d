#include "cubist/baker/segmentation/segmentation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "cubist/engine/error.h"
#include "cubist/baker/segmentation/segmentation_graph.h"
#include "cubist/baker/common/union_find.h"

namespace cubist {
namespace {

using detail::CutEdge;
using detail::CutSurface;

double pathLength(const TriangleMesh& s, const std::vector<uint32_t>& path, bool closed) {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    length += glm::length(s.positions[path[i + 1]] - s.positions[path[i]]);
  if (closed && path.size() > 1) length += glm::length(s.positions[path.front()] - s.positions[path.back()]);
  return length;
}

// Index into `path` of the vertex nearest to relative arc length t in [0, 1].
std::size_t vertexAtArcFraction(const TriangleMesh& s, const std::vector<uint32_t>& path,
                                bool closed, double t) {
  const double target = t * pathLength(s, path, closed);
  double walked = 0.0;
  std::size_t best = 0;
  double bestGap = target;
  for (std::size_t i = 1; i <= path.size() - (closed ? 0 : 1); ++i) {
    walked += glm::length(s.positions[path[i % path.size()]] - s.positions[path[i - 1]]);
    if (std::abs(walked - target) < bestGap) {
      bestGap = std::abs(walked - target);
      best = i % path.size();
    }
  }
  return best;
}

double strokeSpacing(const TriangleMesh& mesh, const std::vector<StrokePaths>& strokes,
                     const SegmentationOptions& options) {
  const double diagonal = boundingBox(mesh.positions).diagonal();
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < strokes.size(); ++a)
    for (std::size_t b = a + 1; b < strokes.size(); ++b)
      for (uint32_t u : strokes[a].meshPath)
        for (uint32_t v : strokes[b].meshPath)
          closest = std::min(closest, glm::length(mesh.positions[u] - mesh.positions[v]));
  return std::clamp(closest, options.minSampleSpacing * diagonal, options.maxSampleSpacing * diagonal);
}

struct Builder {
  const std::vector<StrokePaths>& strokes;
  std::vector<uint32_t> meshSample, polycubeSample;  // per sample: vertex
  std::vector<std::string> sampleStroke;
  std::vector<std::size_t> samplePoint;  // index into the point samples, or npos for strokes
  std::unordered_map<uint32_t, uint32_t> sampleOfMeshVertex;
  std::vector<CutEdge> edges;

  uint32_t addSample(uint32_t meshVertex, uint32_t polycubeVertex, const std::string& stroke) {
    const auto [it, inserted] = sampleOfMeshVertex.try_emplace(meshVertex, uint32_t(meshSample.size()));
    if (inserted) {
      meshSample.push_back(meshVertex);
      polycubeSample.push_back(polycubeVertex);
      sampleStroke.push_back(stroke);
      samplePoint.push_back(std::string::npos);
    } else if (polycubeSample[it->second] != polycubeVertex) {
      throw InputError("strokes '" + sampleStroke[it->second] + "' and '" + stroke +
                       "' meet on the mesh but not at the same point on the polycube; make the "
                       "two strokes cross (or end) at corresponding points on both surfaces");
    }
    return it->second;
  }

  void sampleStrokes(const TriangleMesh& mesh, const TriangleMesh& polycube, double spacing) {
    for (std::size_t i = 0; i < strokes.size(); ++i) {
      const StrokePaths& s = strokes[i];
      const double length = pathLength(mesh, s.meshPath, s.closed);
      const std::size_t m = std::max<std::size_t>(s.closed ? 3 : 2, std::size_t(std::floor(length / spacing)) + 2);
      const std::size_t intervals = s.closed ? m : m - 1;
      std::vector<std::size_t> onMesh, onPolycube;
      for (std::size_t k = 0; k < m; ++k) {
        const double t = double(k) / double(intervals);
        const std::size_t a = vertexAtArcFraction(mesh, s.meshPath, s.closed, t);
        const std::size_t b = vertexAtArcFraction(polycube, s.polycubePath, s.closed, t);
        if (!onMesh.empty() && (a <= onMesh.back() || b <= onPolycube.back())) continue;
        onMesh.push_back(a);
        onPolycube.push_back(b);
      }
      if (onMesh.size() < (s.closed ? 3u : 2u))
        throw InputError("stroke '" + s.name + "' is too short to sample; draw it longer or remove it");
      std::vector<uint32_t> ids;
      for (std::size_t k = 0; k < onMesh.size(); ++k)
        ids.push_back(addSample(s.meshPath[onMesh[k]], s.polycubePath[onPolycube[k]], s.name));
      const std::size_t segments = s.closed ? onMesh.size() : onMesh.size() - 1;
      for (std::size_t k = 0; k < segments; ++k) {
        const std::size_t k1 = (k + 1) % onMesh.size();
        CutEdge e{ids[k], ids[k1], slice(s.meshPath, onMesh[k], onMesh[k1]),
                  slice(s.polycubePath, onPolycube[k], onPolycube[k1]), int(i)};
        edges.push_back(std::move(e));
      }
    }
  }

  static std::vector<uint32_t> slice(const std::vector<uint32_t>& path, std::size_t from, std::size_t to) {
    std::vector<uint32_t> out;
    for (std::size_t i = from;; i = (i + 1) % path.size()) {
      out.push_back(path[i]);
      if (i == to && out.size() > 1) break;
    }
    return out;
  }
};

// Sample pairs whose Voronoi regions on `side` share an edge, shortest estimated path first.
std::vector<std::pair<uint32_t, uint32_t>> voronoiNeighbours(const CutSurface& side) {
  const SurfaceGraph& graph = side.graph();
  const ShortestPaths voronoi = multiSourceDijkstra(graph, side.sampleVertex());
  std::map<std::pair<uint32_t, uint32_t>, double> best;
  for (uint32_t e = 0; e < graph.edgeCount(); ++e) {
    const auto [a, b] = graph.edges()[e];
    const uint32_t sa = voronoi.source[a], sb = voronoi.source[b];
    if (sa == sb || sa == kNone || sb == kNone) continue;
    const double estimate = voronoi.distance[a] + graph.edgeLength(e) + voronoi.distance[b];
    const auto key = std::minmax(sa, sb);
    auto [it, inserted] = best.try_emplace({key.first, key.second}, estimate);
    if (!inserted) it->second = std::min(it->second, estimate);
  }
  std::vector<std::pair<double, std::pair<uint32_t, uint32_t>>> sorted;
  for (const auto& [pair, estimate] : best) sorted.push_back({estimate, pair});
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (const auto& entry : sorted) pairs.push_back(entry.second);
  return pairs;
}

// Keeps an extra sample only if it lies in the same stroke region on both surfaces and at
// least half the sample spacing from the strokes and from the samples kept before it.
void addPointSamples(Builder& builder, const TriangleMesh& mesh, const TriangleMesh& polycube,
                     const std::vector<PointSample>& points, double spacing) {
  if (points.empty()) return;
  const std::vector<uint32_t> meshRegion = detail::strokeRegionKeys(mesh, builder.edges, true);
  const std::vector<uint32_t> polycubeRegion = detail::strokeRegionKeys(polycube, builder.edges, false);
  std::vector<glm::dvec3> taken;  // on M: stroke vertices and kept samples
  for (const CutEdge& e : builder.edges)
    for (uint32_t v : e.meshPath) taken.push_back(mesh.positions[v]);
  std::vector<glm::dvec3> takenOnPolycube;
  for (const CutEdge& e : builder.edges)
    for (uint32_t v : e.polycubePath) takenOnPolycube.push_back(polycube.positions[v]);
  const double clearance = 0.5 * spacing;
  const auto clear = [&](const std::vector<glm::dvec3>& near, const glm::dvec3& p) {
    return std::none_of(near.begin(), near.end(), [&](const glm::dvec3& q) { return glm::length(p - q) < clearance; });
  };
  for (const PointSample& p : points) {
    if (meshRegion[p.meshVertex] != polycubeRegion[p.polycubeVertex] || meshRegion[p.meshVertex] == detail::kOnStroke) continue;
    if (!clear(taken, mesh.positions[p.meshVertex]) || !clear(takenOnPolycube, polycube.positions[p.polycubeVertex]))
      continue;
    builder.samplePoint[builder.addSample(p.meshVertex, p.polycubeVertex, p.name)] = std::size_t(&p - points.data());
    taken.push_back(mesh.positions[p.meshVertex]);
    takenOnPolycube.push_back(polycube.positions[p.polycubeVertex]);
  }
}

std::vector<uint32_t> freePath(const CutSurface& side, uint32_t a, uint32_t b) {
  std::vector<uint32_t> path = shortestPath(side.graph(), side.sampleVertex()[a], side.sampleVertex()[b],
                                            [&](uint32_t v) { return side.occupied(v); });
  return side.isFree(path) ? path : std::vector<uint32_t>{};
}

}  // namespace

std::string describePatch(const Patch& patch);
std::string matchPatches(Segmentation& result, const std::vector<CutEdge>& edges,
                         const std::vector<StrokePaths>& strokes);

namespace {

// Point samples whose cut edges form a piece of the cut graph apart from the piece with the
// strokes (or from the largest piece): such a piece makes an annulus, so they are dropped.
std::vector<std::size_t> strandedPointSamples(const Builder& builder) {
  const std::size_t n = builder.meshSample.size();
  detail::UnionFind pieces(n);
  const auto find = [&](uint32_t x) { return pieces.find(x); };
  for (const CutEdge& e : builder.edges) pieces.unite(e.from, e.to);
  std::map<uint32_t, std::size_t> size;
  std::set<uint32_t> withStroke;
  for (uint32_t s = 0; s < n; ++s) {
    ++size[find(s)];
    if (builder.samplePoint[s] == std::string::npos) withStroke.insert(find(s));
  }
  uint32_t main = find(0);
  for (const auto& [root, count] : size)
    if (count > size[main]) main = root;
  std::vector<std::size_t> stranded;
  for (uint32_t s = 0; s < n; ++s) {
    const uint32_t root = find(s);
    if (root != main && !withStroke.count(root) && size[root] > 1) stranded.push_back(builder.samplePoint[s]);
  }
  return stranded;
}

// Sample pairs (nearest first, on M) from different pieces of the cut graph, where a piece
// counts only if it has a cut edge; empty when the cut graph is in one piece.
std::vector<std::pair<uint32_t, uint32_t>> nearestUnjoinedPieces(const Builder& builder, const TriangleMesh& mesh) {
  const std::size_t n = builder.meshSample.size();
  detail::UnionFind pieces(n);
  const auto find = [&](uint32_t x) { return pieces.find(x); };
  std::vector<bool> hasEdge(n, false);
  for (const CutEdge& e : builder.edges) {
    pieces.unite(e.from, e.to);
    hasEdge[e.from] = hasEdge[e.to] = true;
  }
  std::vector<uint32_t> members;
  std::set<uint32_t> roots;
  for (uint32_t s = 0; s < n; ++s)
    if (hasEdge[s]) {
      members.push_back(s);
      roots.insert(find(s));
    }
  std::vector<std::pair<double, std::pair<uint32_t, uint32_t>>> candidates;
  if (roots.size() < 2) return {};
  for (std::size_t i = 0; i < members.size(); ++i)
    for (std::size_t j = i + 1; j < members.size(); ++j) {
      const uint32_t a = members[i], b = members[j];
      if (find(a) == find(b)) continue;
      candidates.push_back({glm::length(mesh.positions[builder.meshSample[a]] - mesh.positions[builder.meshSample[b]]), {a, b}});
    }
  std::sort(candidates.begin(), candidates.end());
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (const auto& c : candidates) pairs.push_back(c.second);
  return pairs;
}

Segmentation segmentOnce(const TriangleMesh& mesh, const TriangleMesh& polycube,
                         const std::vector<StrokePaths>& strokes, const std::vector<PointSample>& pointSamples,
                         const SegmentationOptions& options, std::vector<std::size_t>& stranded) {
  Builder builder{strokes, {}, {}, {}, {}, {}, {}};
  const double spacing = strokeSpacing(mesh, strokes, options);
  builder.sampleStrokes(mesh, polycube, spacing);
  Segmentation result;
  const std::size_t strokeSamples = builder.meshSample.size();
  result.pointSamplesOffered = pointSamples.size();
  addPointSamples(builder, mesh, polycube, pointSamples, spacing);
  result.pointSamplesKept = builder.meshSample.size() - strokeSamples;
  if (builder.meshSample.size() < 3)
    throw InputError("fewer than three samples to segment with; add strokes");
  CutSurface onMesh(mesh, builder.meshSample), onPolycube(polycube, builder.polycubeSample);

  std::set<std::pair<uint32_t, uint32_t>> joined;
  for (uint32_t e = 0; e < builder.edges.size(); ++e) {
    const CutEdge& edge = builder.edges[e];
    if (!onMesh.isFree(edge.meshPath) || !onPolycube.isFree(edge.polycubePath))
      throw InputError("stroke '" + strokes[std::size_t(edge.stroke)].name +
                       "' runs along another stroke; strokes may cross but not overlap");
    onMesh.draw(e, edge.meshPath);
    onPolycube.draw(e, edge.polycubePath);
    joined.insert(std::minmax(edge.from, edge.to));
  }

  result.strokeSegments = builder.edges.size();
  // A path is kept if it is free on both surfaces and enters its samples in the same cyclic
  // order among the cut edges already there on both.
  const auto tryJoin = [&](uint32_t a, uint32_t b) {
    std::vector<uint32_t> meshPath = freePath(onMesh, a, b);
    std::vector<uint32_t> polycubePath = meshPath.empty() ? meshPath : freePath(onPolycube, a, b);
    if (polycubePath.empty()) return false;
    builder.edges.push_back({a, b, std::move(meshPath), std::move(polycubePath), -1});
    const bool sameOrder =
        detail::sameCycle(onMesh.rotationAt(a, builder.edges, true), onPolycube.rotationAt(a, builder.edges, false)) &&
        detail::sameCycle(onMesh.rotationAt(b, builder.edges, true), onPolycube.rotationAt(b, builder.edges, false));
    if (!sameOrder) {
      builder.edges.pop_back();
      return false;
    }
    const uint32_t id = uint32_t(builder.edges.size() - 1);
    onMesh.draw(id, builder.edges.back().meshPath);
    onPolycube.draw(id, builder.edges.back().polycubePath);
    joined.insert(std::minmax(a, b));
    return true;
  };
  for (const auto& [a, b] : voronoiNeighbours(onMesh)) {
    if (joined.count({a, b})) continue;
    if (tryJoin(a, b)) ++result.pathsKept;
    else ++result.pathsRejected;
  }
  // Pieces of the cut graph that no kept path joins leave annuli between them (a body with
  // several limb loops whose Voronoi paths were all refused): join them by the nearest pairs
  // of samples that pass the same checks.
  for (int round = 0; round < 64; ++round) {
    const auto pair = nearestUnjoinedPieces(builder, mesh);
    bool connected = false;
    for (std::size_t k = 0; k < pair.size() && k < 100 && !connected; ++k)
      connected = tryJoin(pair[k].first, pair[k].second);
    if (!connected) break;
    ++result.pathsKept;
    ++result.piecesJoined;
  }

  result.mesh = {&mesh, builder.meshSample};
  result.polycube = {&polycube, builder.polycubeSample};
  result.sampleStroke = builder.sampleStroke;
  result.meshPatches = detail::extractPatches(onMesh, result.meshTrianglePatch);
  result.polycubePatches = detail::extractPatches(onPolycube, result.polycubeTrianglePatch);
  result.inconsistency = matchPatches(result, builder.edges, strokes);
  stranded = strandedPointSamples(builder);
  return result;
}

}  // namespace

Segmentation segment(const TriangleMesh& mesh, const TriangleMesh& polycube,
                     const std::vector<StrokePaths>& strokes,
                     const std::vector<PointSample>& pointSamples, const SegmentationOptions& options) {
  std::vector<PointSample> points = pointSamples;
  for (int attempt = 0;; ++attempt) {
    std::vector<std::size_t> stranded;
    Segmentation result = segmentOnce(mesh, polycube, strokes, points, options, stranded);
    if (result.inconsistency.empty() || stranded.empty() || attempt == 8) {
      result.pointSamplesOffered = pointSamples.size();
      return result;
    }
    std::sort(stranded.rbegin(), stranded.rend());
    for (std::size_t i : stranded) points.erase(points.begin() + std::ptrdiff_t(i));
  }
}

}  // namespace cubist
