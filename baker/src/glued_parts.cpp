#include "glued_parts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>

#include "cubist/baker/surface_graph.h"
#include "cubist/baker/surface_query.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Dijkstra over M's edges out to a radius, reusing its arrays: one search per body face.
class BoundedSearch {
public:
  explicit BoundedSearch(const SurfaceGraph& graph) : graph_(graph), distance_(graph.vertexCount(), kInfinity) {}

  void run(const std::vector<std::pair<uint32_t, double>>& sources, double radius) {
    for (uint32_t v : touched_) distance_[v] = kInfinity;
    touched_.clear();
    using Entry = std::pair<double, uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (const auto& [v, d] : sources) relax(v, d, queue);
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > distance_[v]) continue;
      for (std::size_t slot = graph_.firstNeighbour(v); slot < graph_.endNeighbour(v); ++slot) {
        const double candidate = d + graph_.edgeLength(graph_.neighbourEdge(slot));
        if (candidate < radius) relax(graph_.neighbour(slot), candidate, queue);
      }
    }
  }
  bool reached(uint32_t v) const { return distance_[v] < kInfinity; }
  double distance(uint32_t v) const { return distance_[v]; }

private:
  template <class Queue>
  void relax(uint32_t v, double d, Queue& queue) {
    if (d >= distance_[v]) return;
    if (distance_[v] == kInfinity) touched_.push_back(v);
    distance_[v] = d;
    queue.push({d, v});
  }

  const SurfaceGraph& graph_;
  std::vector<double> distance_;
  std::vector<uint32_t> touched_;
};

// What the search needs: M, where its vertices lie on the lattice, and the search itself.
struct Context {
  const Voxels& voxels;
  const TriangleMesh& mesh;
  const SurfaceQuery& query;
  const LatticeFrame& frame;
  const GluedPartOptions& options;
  std::vector<glm::dvec3> local;                                     // M's vertices in cells
  std::unordered_map<std::size_t, std::vector<uint32_t>> verticesIn;  // by cell index
  BoundedSearch search;

  const std::vector<uint32_t>* in(const glm::ivec3& c) const {
    const auto it = verticesIn.find(voxels.index(c));
    return it == verticesIn.end() ? nullptr : &it->second;
  }

  // M's vertices around where the body's own surface leaves the body cell along the step (the
  // first crossing of the ray from the cell's centre), at their distances from it; none if M
  // does not cross within a cell and a half.
  std::vector<std::pair<uint32_t, double>> bodySurface(const glm::ivec3& body, const glm::ivec3& step) const {
    const glm::dvec3 from = frame.world(glm::dvec3(body) + 0.5);
    const auto hit = query.intersect(from, frame.rotation * glm::dvec3(step), 0.0, 1.5 * frame.cellSize);
    std::vector<std::pair<uint32_t, double>> corners;
    if (hit)
      for (uint32_t corner : mesh.triangles[hit->triangle]) corners.push_back({corner, glm::length(mesh.positions[corner] - hit->point)});
    return corners;
  }

  // The vertices in cell `body + step` that lie on another sheet than the body's own surface.
  std::vector<uint32_t> otherSheet(const glm::ivec3& body, const glm::ivec3& step) {
    const std::vector<uint32_t>* candidates = in(body + step);
    if (!candidates) return {};
    const std::vector<std::pair<uint32_t, double>> sources = bodySurface(body, step);
    if (sources.empty()) return {};
    search.run(sources, options.farAlongM * frame.cellSize);
    std::vector<uint32_t> other;
    for (uint32_t v : *candidates)
      if (!search.reached(v)) other.push_back(v);
    return other;
  }
};

int axisOf(const glm::ivec3& step) { return step.x != 0 ? 0 : (step.y != 0 ? 1 : 2); }

// A closed cross-section of the part's surface, in cells: where M's triangles with every corner
// among `part` cross the plane local[axis] = at. The longest closed chain; empty if none.
std::vector<glm::dvec3> crossSection(const Context& ctx, const std::vector<uint8_t>& part, int axis, double at) {
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::size_t>> segmentsAt;  // by crossed edge
  std::vector<std::array<std::pair<uint32_t, uint32_t>, 2>> segments;
  const auto above = [&](uint32_t v) { return ctx.local[v][axis] >= at; };
  for (const auto& t : ctx.mesh.triangles) {
    if (!part[t[0]] || !part[t[1]] || !part[t[2]]) continue;
    std::array<std::pair<uint32_t, uint32_t>, 2> crossed;
    int count = 0;
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = t[std::size_t(c)], b = t[std::size_t((c + 1) % 3)];
      if (above(a) != above(b)) crossed[std::size_t(std::min(count++, 1))] = {std::min(a, b), std::max(a, b)};
    }
    if (count != 2) continue;
    for (const auto& edge : crossed) segmentsAt[edge].push_back(segments.size());
    segments.push_back(crossed);
  }
  const auto pointOn = [&](const std::pair<uint32_t, uint32_t>& edge) {
    const glm::dvec3 p = ctx.local[edge.first], q = ctx.local[edge.second];
    return glm::mix(p, q, (at - p[axis]) / (q[axis] - p[axis]));
  };
  std::vector<uint8_t> used(segments.size(), 0);
  std::vector<glm::dvec3> best;
  for (std::size_t start = 0; start < segments.size(); ++start) {
    if (used[start]) continue;
    std::vector<glm::dvec3> chain;
    std::size_t s = start;
    std::pair<uint32_t, uint32_t> edge = segments[s][0];
    bool closed = false;
    while (true) {
      used[s] = 1;
      chain.push_back(pointOn(edge));
      edge = segments[s][0] == edge ? segments[s][1] : segments[s][0];
      const std::vector<std::size_t>& next = segmentsAt[edge];
      if (next.size() != 2) break;  // M is closed: an open chain leaves the part
      s = next[0] == s ? next[1] : next[0];
      if (s == start) {
        closed = true;
        break;
      }
      if (used[s]) break;
    }
    if (closed && chain.size() > best.size()) best = std::move(chain);
  }
  return best;
}

// The part's stroke, around the slot cell `slot`: its cross-section of M, and where the same
// directions from the column cell's centre leave that cell's square.
ThinPartLoop loopAround(const Context& ctx, const std::vector<uint8_t>& part, const glm::ivec3& slot,
                        const glm::ivec3& away, int axis, double at) {
  const std::vector<glm::dvec3> ring = crossSection(ctx, part, axis, at);
  if (ring.size() < 3) return {};
  glm::dvec3 centroid(0.0);
  for (const glm::dvec3& p : ring) centroid += p / double(ring.size());
  // The ring must go around the part in this cell, not around the body.
  if (glm::any(glm::lessThan(centroid, glm::dvec3(slot) - 0.5)) || glm::any(glm::greaterThan(centroid, glm::dvec3(slot) + 1.5)))
    return {};
  const int count = std::min<int>(ctx.options.loopPoints, int(ring.size()));
  const glm::dvec3 column = glm::dvec3(slot + away) + 0.5;
  ThinPartLoop loop;
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 p = ring[std::size_t(i) * ring.size() / std::size_t(count)];
    glm::dvec3 direction = p - centroid;
    direction[axis] = 0.0;
    const double reach = std::max({std::abs(direction.x), std::abs(direction.y), std::abs(direction.z)});
    if (reach < 1e-9) return {};
    glm::dvec3 q = column + direction * (0.5 / reach);
    q[axis] = at;
    loop.meshPoints.push_back(ctx.frame.world(p));
    loop.polycubePoints.push_back(ctx.frame.world(q));
  }
  return loop;
}

// The straight runs of at least minRun cells along an axis other than the step's, in `cells`.
std::vector<std::vector<glm::ivec3>> straightRuns(const Voxels& v, const std::map<std::size_t, std::vector<uint32_t>>& cells,
                                                  const glm::ivec3& step, int minRun) {
  std::vector<std::vector<glm::ivec3>> runs;
  std::vector<uint8_t> taken(v.filled.size(), 0);
  for (int axis = 0; axis < 3; ++axis) {
    if (axis == axisOf(step)) continue;
    glm::ivec3 along(0);
    along[axis] = 1;
    for (const auto& [index, vertices] : cells) {
      const glm::ivec3 first = v.cell(index);
      if (taken[index] || cells.count(v.index(first - along))) continue;
      std::vector<glm::ivec3> run;
      for (glm::ivec3 c = first; v.inside(c) && cells.count(v.index(c)) && !taken[v.index(c)]; c += along) run.push_back(c);
      if (int(run.size()) < minRun) continue;
      for (const glm::ivec3& c : run) taken[v.index(c)] = 1;
      runs.push_back(std::move(run));
    }
  }
  return runs;
}


// Beyond each end of the run, past at most two more empty cells (the part comes nearer the
// body there), the part meets a filled cell. The end nearer the body along M is where M joins
// the part to it: the column is joined to that cell. The other is the part's tip resting on
// the body: that cell is emptied too, so that the column hangs from the joined end only.
void extendToTheBody(Context& ctx, GluedPart& p, const std::vector<glm::ivec3>& run, const glm::ivec3& clearest,
                     const std::map<std::size_t, std::vector<uint32_t>>& gluedCells) {
  ctx.search.run(ctx.bodySurface(clearest - p.away, p.away), kInfinity);
  double partFromBody = kInfinity;
  for (const glm::ivec3& c : run)
    for (uint32_t v : gluedCells.at(ctx.voxels.index(c))) partFromBody = std::min(partFromBody, ctx.search.distance(v));
  const glm::ivec3 along = run[1] - run[0];
  for (const auto& [end, step] : {std::pair{run.front(), -along}, std::pair{run.back(), along}}) {
    glm::ivec3 c = end + step;
    for (int gap = 0; gap < 2 && ctx.voxels.inside(c) && !ctx.voxels.at(c); ++gap, c += step) {
      p.slot.push_back(c);
      p.column.push_back(c + p.away);
    }
    const std::vector<uint32_t>* there = ctx.in(c);
    if (!ctx.voxels.at(c) || !there) continue;
    double fromBody = kInfinity;
    for (uint32_t v : *there) fromBody = std::min(fromBody, ctx.search.distance(v));
    const bool joined = fromBody < partFromBody;
    if (joined) p.joins.push_back(c);
    else p.slot.push_back(c);
    p.column.push_back(c + p.away);
  }
}

// Whether the 2 x 2 x 2 block of cells from `corner` makes the surface non-manifold: its filled
// cells, or its empty ones, are not face-connected within it.
bool blockSplit(const Voxels& v, const glm::ivec3& corner) {
  std::array<bool, 8> full;
  for (int b = 0; b < 8; ++b) full[std::size_t(b)] = v.at(corner + glm::ivec3(b & 1, (b >> 1) & 1, (b >> 2) & 1));
  for (const bool state : {true, false}) {
    int first = -1;
    for (int b = 0; b < 8 && first < 0; ++b)
      if (full[std::size_t(b)] == state) first = b;
    if (first < 0) continue;
    int reached = 1 << first, frontier = reached;
    while (frontier) {
      int next = 0;
      for (int b = 0; b < 8; ++b)
        if (frontier & (1 << b))
          for (int axis = 0; axis < 3; ++axis) {
            const int n = b ^ (1 << axis);
            if (full[std::size_t(n)] == state && !(reached & (1 << n))) next |= 1 << n;
          }
      reached |= next;
      frontier = next;
    }
    for (int b = 0; b < 8; ++b)
      if (full[std::size_t(b)] == state && !(reached & (1 << b))) return true;
  }
  return false;
}

}  // namespace

std::vector<GluedPart> findGluedParts(const Voxels& voxels, const TriangleMesh& mesh, const SurfaceGraph& graph,
                                      const SurfaceQuery& meshQuery, const LatticeFrame& frame,
                                      const GluedPartOptions& options) {
  CUBIST_ASSERT(graph.vertexCount() == mesh.positions.size(), "the surface graph is not of this mesh");
  Context ctx{voxels, mesh, meshQuery, frame, options, {}, {}, BoundedSearch(graph)};
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    ctx.local.push_back(frame.local(mesh.positions[v]));
    ctx.verticesIn[voxels.index(frame.cellOf(voxels, mesh.positions[v]))].push_back(v);
  }
  // Per face step, the empty cells beside the body holding another sheet, with its vertices.
  std::array<std::map<std::size_t, std::vector<uint32_t>>, 6> glued;
  for (std::size_t i = 0; i < voxels.filled.size(); ++i) {
    if (!voxels.filled[i]) continue;
    const glm::ivec3 body = voxels.cell(i);
    for (std::size_t s = 0; s < kFaceSteps.size(); ++s) {
      if (voxels.at(body + kFaceSteps[s])) continue;
      std::vector<uint32_t> other = ctx.otherSheet(body, kFaceSteps[s]);
      if (!other.empty()) glued[s][voxels.index(body + kFaceSteps[s])] = std::move(other);
    }
  }
  std::vector<GluedPart> parts;
  std::vector<uint8_t> part(mesh.positions.size(), 0);
  for (std::size_t s = 0; s < kFaceSteps.size(); ++s) {
    const glm::ivec3 away = kFaceSteps[s];
    for (const std::vector<glm::ivec3>& run : straightRuns(voxels, glued[s], away, options.minRun)) {
      const int axis = axisOf(run[1] - run[0]);
      GluedPart p{away, run, {}, {}, {}};
      for (const glm::ivec3& c : run) p.column.push_back(c + away);
      // The run's cell where the part is most clearly another sheet: at its other cells the
      // ray from the body may meet the part first.
      const auto share = [&](const glm::ivec3& c) {
        return double(glued[s].at(voxels.index(c)).size()) / double(ctx.in(c)->size());
      };
      const glm::ivec3 clearest = *std::max_element(run.begin(), run.end(), [&](const glm::ivec3& a, const glm::ivec3& b) { return share(a) < share(b); });
      // The part's surface: M's vertices around the run that are far along M from the body's
      // surface beside that cell.
      ctx.search.run(ctx.bodySurface(clearest - away, away), options.farAlongM * frame.cellSize);
      const glm::ivec3 low = glm::min(run.front(), run.back()) - 1, high = glm::max(run.front(), run.back()) + 1;
      for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::ivec3 c = frame.cellOf(voxels, mesh.positions[v]);
        part[v] = !ctx.search.reached(v) && glm::all(glm::greaterThanEqual(c, low)) && glm::all(glm::lessThanEqual(c, high));
      }
      extendToTheBody(ctx, p, run, clearest, glued[s]);
      // The stroke goes around the run's middle, or the cell nearest it where it can.
      std::vector<glm::ivec3> nearMiddleFirst = run;
      const glm::ivec3 middle = run[run.size() / 2];
      const auto offMiddle = [&](const glm::ivec3& c) { return std::abs(c[axis] - middle[axis]) * 2 + (c[axis] < middle[axis]); };
      std::stable_sort(nearMiddleFirst.begin(), nearMiddleFirst.end(), [&](const glm::ivec3& a, const glm::ivec3& b) { return offMiddle(a) < offMiddle(b); });
      for (const glm::ivec3& slot : nearMiddleFirst) {
        // The column cell's four sides around the axis must be free, so that the loop is on P.
        bool free = true;
        for (const glm::ivec3& side : kFaceSteps)
          if (axisOf(side) != axis && voxels.at(slot + away + side) && side != -away) free = false;
        if (!free) continue;
        double at = 0.0;
        const std::vector<uint32_t>& vertices = glued[s].at(voxels.index(slot));
        for (uint32_t v : vertices) at += ctx.local[v][axis] / double(vertices.size());
        p.loop = loopAround(ctx, part, slot, away, axis, at);
        if (!p.loop.meshPoints.empty()) break;
      }
      if (!p.loop.meshPoints.empty()) parts.push_back(std::move(p));
    }
  }
  return parts;
}

void separateGluedParts(Voxels& voxels, const std::vector<GluedPart>& parts) {
  std::vector<uint8_t> kept(voxels.filled.size(), 0);
  std::vector<glm::ivec3> columns;
  for (const GluedPart& p : parts) {
    for (const glm::ivec3& c : p.slot) voxels.filled[voxels.index(c)] = 0;
    for (const glm::ivec3& c : p.column) {
      voxels.filled[voxels.index(c)] = kept[voxels.index(c)] = 1;
      columns.push_back(c);
    }
    for (const glm::ivec3& c : p.joins) kept[voxels.index(c)] = 1;
  }
  // Where a column cell now meets a body cell only along an edge or at a corner (beside the
  // root of the cow's tail), the one body cell whose removal mends that block goes.
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (const glm::ivec3& c : columns)
      for (int b = 0; b < 8; ++b) {
        const glm::ivec3 corner = c - glm::ivec3(b & 1, (b >> 1) & 1, (b >> 2) & 1);
        if (!blockSplit(voxels, corner)) continue;
        for (int k = 0; k < 8; ++k) {
          const glm::ivec3 cell = corner + glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
          if (!voxels.at(cell) || kept[voxels.index(cell)]) continue;
          voxels.filled[voxels.index(cell)] = 0;
          if (!blockSplit(voxels, corner)) {
            changed = true;
            break;
          }
          voxels.filled[voxels.index(cell)] = 1;
        }
      }
    if (!changed) break;
  }
}

}  // namespace cubist
