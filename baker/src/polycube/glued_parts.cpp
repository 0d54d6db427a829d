#include "cubist/baker/polycube/glued_parts.h"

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

#include "cubist/baker/common/surface_graph.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Dijkstra over M's edges out to a radius, reusing its arrays: one search per body face. It
// ends early once every one of `targets` is reached (within the radius), which is where a face
// has no other sheet beside it: nearly every face.
class BoundedSearch {
public:
  explicit BoundedSearch(const SurfaceGraph& graph)
      : graph_(graph), distance_(graph.vertexCount(), kInfinity), target_(graph.vertexCount(), 0) {}

  void run(const std::vector<std::pair<uint32_t, double>>& sources, double radius,
           const std::vector<uint32_t>& targets = {}) {
    for (uint32_t v : touched_) distance_[v] = kInfinity;
    touched_.clear();
    for (uint32_t v : targets) target_[v] = 1;
    targetsLeft_ = targets.empty() ? SIZE_MAX : targets.size();
    using Entry = std::pair<double, uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (const auto& [v, d] : sources) relax(v, d, queue);
    while (!queue.empty() && targetsLeft_ > 0) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > distance_[v]) continue;
      for (std::size_t slot = graph_.firstNeighbour(v); slot < graph_.endNeighbour(v); ++slot) {
        const double candidate = d + graph_.edgeLength(graph_.neighbourEdge(slot));
        if (candidate < radius) relax(graph_.neighbour(slot), candidate, queue);
      }
    }
    for (uint32_t v : targets) target_[v] = 0;
  }
  // Within the radius (for targets after an early end; for every vertex otherwise).
  bool reached(uint32_t v) const { return distance_[v] < kInfinity; }

private:
  template <class Queue>
  void relax(uint32_t v, double d, Queue& queue) {
    if (d >= distance_[v]) return;
    if (distance_[v] == kInfinity) {
      touched_.push_back(v);
      if (target_[v]) --targetsLeft_;
    }
    distance_[v] = d;
    queue.push({d, v});
  }

  const SurfaceGraph& graph_;
  std::vector<double> distance_;
  std::vector<uint8_t> target_;
  std::vector<uint32_t> touched_;
  std::size_t targetsLeft_ = 0;
};

// What the search needs: M, where its vertices lie on the lattice, and the search itself.
struct Context {
  const Voxels& voxels;
  const TriangleMesh& mesh;
  const SurfaceQuery& query;
  const LatticeFrame& frame;
  const GluedPartOptions& options;
  std::vector<glm::dvec3> local;                                     // M's vertices in cells
  std::vector<glm::ivec3> cellOfVertex;
  std::unordered_map<std::size_t, std::vector<uint32_t>> verticesIn;  // by cell index
  BoundedSearch search;

  const std::vector<uint32_t>* in(const glm::ivec3& c) const {
    const auto it = verticesIn.find(voxels.index(c));
    return it == verticesIn.end() ? nullptr : &it->second;
  }

  // M's vertices around where M first crosses the ray from the cell's centre along the step
  // within `reach` cells, at their distances from the crossing; none if it does not.
  std::vector<std::pair<uint32_t, double>> crossing(const glm::ivec3& cell, const glm::ivec3& step, double reach) const {
    const glm::dvec3 from = frame.world(glm::dvec3(cell) + 0.5);
    const auto hit = query.intersect(from, frame.rotation * glm::dvec3(step), 0.0, reach * frame.cellSize);
    std::vector<std::pair<uint32_t, double>> corners;
    if (hit)
      for (uint32_t corner : mesh.triangles[hit->triangle]) corners.push_back({corner, glm::length(mesh.positions[corner] - hit->point)});
    return corners;
  }
  // Where the body's own surface leaves a body cell along the step.
  std::vector<std::pair<uint32_t, double>> bodySurface(const glm::ivec3& body, const glm::ivec3& step) const {
    return crossing(body, step, 1.5);
  }

  // The vertices of `vertices` that the search from `sources` reaches, and those it does not.
  std::pair<std::vector<uint32_t>, std::vector<uint32_t>> split(const std::vector<uint32_t>& vertices,
                                                                const std::vector<std::pair<uint32_t, double>>& sources) {
    if (sources.empty()) return {};
    search.run(sources, options.farAlongM * frame.cellSize, vertices);
    std::pair<std::vector<uint32_t>, std::vector<uint32_t>> out;
    for (uint32_t v : vertices) (search.reached(v) ? out.first : out.second).push_back(v);
    return out;
  }

  // The vertices in the empty cell `body + step` that lie on another sheet than the body's own
  // surface: a part resting beside the body.
  std::vector<uint32_t> otherSheet(const glm::ivec3& body, const glm::ivec3& step) {
    const std::vector<uint32_t>* candidates = in(body + step);
    return candidates ? split(*candidates, bodySurface(body, step)).second : std::vector<uint32_t>{};
  }

  // In the filled cell `body` beside an empty one, the vertices of the sheet that M first
  // crosses from its centre toward the empty cell, when the cell also holds vertices far from
  // that sheet along M: a part lying inside the body's outer cells, before its surface.
  std::vector<uint32_t> outerSheet(const glm::ivec3& body, const glm::ivec3& step) {
    const std::vector<uint32_t>* candidates = in(body);
    if (!candidates || candidates->size() < 2) return {};
    auto [outer, inner] = split(*candidates, crossing(body, step, 0.5));
    return inner.empty() ? std::vector<uint32_t>{} : outer;
  }
};

// Cells holding another sheet's vertices (by cell index), for one face step.
using GluedCells = std::map<std::size_t, std::vector<uint32_t>>;

// A straight run of glued cells along the body, on the side `step` of it.
struct Run {
  std::size_t step;
  std::vector<glm::ivec3> cells;
  std::size_t vertices = 0;  // the other sheet's, in all its cells
};

int axisOf(const glm::ivec3& step) { return step.x != 0 ? 0 : (step.y != 0 ? 1 : 2); }

// The part's cross-section in the slot cell as a loop of M's vertices: of the closed chains
// where M's triangles with every corner among `near` cross the plane local[axis] = at, the one
// whose centroid is nearest the cell's centre (inside the cell), each crossed edge replaced by
// its end nearer the plane. Consecutive vertices then share a triangle edge, so the stroke runs
// along M's edges. Empty if there is no such chain or its vertex loop touches itself. A
// body's chains are open: they leave `near`.
std::vector<uint32_t> crossSection(const Context& ctx, const std::vector<uint8_t>& near, const glm::ivec3& slot, int axis,
                                   double at) {
  using Edge = std::pair<uint32_t, uint32_t>;
  std::map<Edge, std::vector<std::size_t>> segmentsAt;
  std::vector<std::array<Edge, 2>> segments;
  const auto above = [&](uint32_t v) { return ctx.local[v][axis] >= at; };
  for (const auto& t : ctx.mesh.triangles) {
    if (!near[t[0]] || !near[t[1]] || !near[t[2]]) continue;
    std::array<Edge, 2> crossed;
    int count = 0;
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = t[std::size_t(c)], b = t[std::size_t((c + 1) % 3)];
      if (above(a) != above(b)) crossed[std::size_t(std::min(count++, 1))] = {std::min(a, b), std::max(a, b)};
    }
    if (count != 2) continue;
    for (const Edge& edge : crossed) segmentsAt[edge].push_back(segments.size());
    segments.push_back(crossed);
  }
  std::vector<uint8_t> used(segments.size(), 0);
  std::vector<uint32_t> best;
  double bestDistance = kInfinity;
  for (std::size_t start = 0; start < segments.size(); ++start) {
    if (used[start]) continue;
    std::vector<Edge> chain;
    std::size_t s = start;
    Edge edge = segments[s][0];
    bool closed = false;
    while (true) {
      used[s] = 1;
      chain.push_back(edge);
      edge = segments[s][0] == edge ? segments[s][1] : segments[s][0];
      const std::vector<std::size_t>& next = segmentsAt[edge];
      if (next.size() != 2) break;  // M is closed: an open chain leaves `near`
      s = next[0] == s ? next[1] : next[0];
      if (s == start) {
        closed = true;
        break;
      }
      if (used[s]) break;
    }
    if (!closed) continue;
    glm::dvec3 centroid(0.0);
    for (const Edge& e : chain) centroid += glm::mix(ctx.local[e.first], ctx.local[e.second], 0.5) / double(chain.size());
    glm::dvec3 off = centroid - (glm::dvec3(slot) + 0.5);
    off[axis] = 0.0;
    const double distance = std::max({std::abs(off.x), std::abs(off.y), std::abs(off.z)});
    if (distance >= 0.5 || distance >= bestDistance) continue;
    std::vector<uint32_t> loop;
    for (const Edge& e : chain) {
      const uint32_t v = std::abs(ctx.local[e.first][axis] - at) <= std::abs(ctx.local[e.second][axis] - at) ? e.first : e.second;
      if (loop.empty() || loop.back() != v) loop.push_back(v);
    }
    while (loop.size() > 1 && loop.back() == loop.front()) loop.pop_back();
    std::vector<uint32_t> sorted = loop;
    std::sort(sorted.begin(), sorted.end());
    if (loop.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) continue;
    bestDistance = distance;
    best = std::move(loop);
  }
  return best;
}

// The part's stroke around the slot cell `slot`: its cross-section's vertex loop on M, and on
// P eight points around the column cell's square at the loop's height, from the direction of
// the loop's first vertex and in the loop's sense.
ThinPartLoop loopAround(const Context& ctx, const std::vector<uint8_t>& near, const glm::ivec3& slot,
                        const glm::ivec3& away, int axis, double at, std::vector<uint32_t>& ring) {
  ring = crossSection(ctx, near, slot, axis, at);
  if (ring.empty() || int(ring.size()) > ctx.options.maxLoopVertices) return {};
  glm::dvec3 centroid(0.0);
  for (uint32_t v : ring) centroid += ctx.local[v] / double(ring.size());
  // Each vertex's direction about the centroid. Where they turn one way all around (the ring is
  // star-shaped about it, as a tail's is), each vertex is paired with where its direction leaves
  // the column cell's square; otherwise eight points go around the square in the ring's sense.
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  std::vector<double> angle;
  for (uint32_t v : ring) angle.push_back(std::atan2(ctx.local[v][w] - centroid[w], ctx.local[v][u] - centroid[u]));
  double turned = 0.0;
  bool oneWay = true;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    double step = angle[(i + 1) % ring.size()] - angle[i];
    step -= 2.0 * kPi * std::round(step / (2.0 * kPi));
    if (i > 0 && (step > 0.0) != (turned > 0.0)) oneWay = false;
    turned += step;
  }
  if (std::abs(turned) < kPi) return {};  // the ring does not go around its centroid
  std::vector<double> directions;
  if (oneWay) {
    directions = angle;
  } else {
    for (int k = 0; k < 8; ++k) directions.push_back(angle[0] + (turned > 0.0 ? 1.0 : -1.0) * 2.0 * kPi * k / 8.0);
  }
  const glm::dvec3 column = glm::dvec3(slot + away) + 0.5;
  ThinPartLoop loop;
  for (uint32_t v : ring) loop.meshPoints.push_back(ctx.mesh.positions[v]);
  for (const double a : directions) {
    glm::dvec3 direction(0.0);
    direction[u] = std::cos(a);
    direction[w] = std::sin(a);
    glm::dvec3 q = column + direction * (0.5 / std::max(std::abs(direction[u]), std::abs(direction[w])));
    q[axis] = centroid[axis];
    loop.polycubePoints.push_back(ctx.frame.world(q));
  }
  return loop;
}

// The straight runs of at least minRun cells along an axis other than the step's, in `cells`.
std::vector<std::vector<glm::ivec3>> straightRuns(const Voxels& v, const GluedCells& cells,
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


// Which way along the run the part's free tip lies: toward the smaller of the two pieces that
// the stroke's loop cuts M into; zero where the loop does not cut M in two (around a handle).
glm::ivec3 towardTheTip(const Context& ctx, const SurfaceGraph& graph, const std::vector<uint32_t>& loop,
                        const glm::ivec3& along, int axis) {
  std::vector<int> piece(ctx.mesh.positions.size(), -1);
  double at = 0.0;
  for (uint32_t v : loop) {
    piece[v] = -2;
    at += ctx.local[v][axis] / double(loop.size());
  }
  std::vector<std::size_t> size;
  std::vector<double> height;
  std::vector<uint32_t> stack;
  for (uint32_t seed = 0; seed < piece.size(); ++seed) {
    if (piece[seed] != -1) continue;
    const int id = int(size.size());
    size.push_back(0);
    height.push_back(0.0);
    piece[seed] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      ++size.back();
      height.back() += ctx.local[v][axis];
      for (std::size_t slot = graph.firstNeighbour(v); slot < graph.endNeighbour(v); ++slot)
        if (piece[graph.neighbour(slot)] == -1) {
          piece[graph.neighbour(slot)] = id;
          stack.push_back(graph.neighbour(slot));
        }
    }
  }
  if (size.size() != 2) return glm::ivec3(0);
  const std::size_t tip = size[0] < size[1] ? 0 : 1;
  return height[tip] / double(size[tip]) > at ? along : -along;
}

// Beyond each end of the run, past empty cells that M passes through (the part comes nearer
// the body there, up to farAlongM of them), the part meets a filled cell. Toward its root the
// column is joined to that cell, or where there is none, the last of those cells is filled to
// join it to the body beside; toward its tip the cell is emptied (the tip resting on the
// body), so that the column hangs from the root only.
void extendToTheBody(const Context& ctx, GluedPart& p, const std::vector<glm::ivec3>& run, const glm::ivec3& tipward) {
  const glm::ivec3 along = run[1] - run[0];
  for (const auto& [end, step] : {std::pair{run.front(), -along}, std::pair{run.back(), along}}) {
    const bool tip = step == tipward;
    glm::ivec3 c = end + step, last = end;
    for (int gap = 0; gap < int(ctx.options.farAlongM) && ctx.voxels.inside(c) && !ctx.voxels.at(c) && ctx.in(c); ++gap, c += step) {
      p.slot.push_back(c);
      p.column.push_back(c + p.away);
      last = c;
    }
    if (ctx.voxels.at(c) && ctx.in(c)) {
      (tip ? p.slot : p.joins).push_back(c);
      p.column.push_back(c + p.away);
      for (glm::ivec3 beyond = c + step; tip && ctx.voxels.at(beyond) && p.beyondTip.size() < 3; beyond += step)
        p.beyondTip.push_back(beyond);
    } else if (!tip && ctx.voxels.at(last - p.away)) {
      p.slot.erase(std::remove(p.slot.begin(), p.slot.end(), last), p.slot.end());
      p.joins.push_back(last);
    }
  }
}

// Cells of another run of the same part join its slot (never its column).
void widenSlot(GluedPart& p, const std::vector<glm::ivec3>& cells) {
  for (const glm::ivec3& c : cells)
    if (std::find(p.column.begin(), p.column.end(), c) == p.column.end() &&
        std::find(p.slot.begin(), p.slot.end(), c) == p.slot.end())
      p.slot.push_back(c);
}

// Per face step, the cells beside the body (empty) or at its surface (filled) that hold a sheet
// other than the body's own, with that sheet's vertices in them.
std::array<GluedCells, 6> gluedCells(Context& ctx) {
  std::array<GluedCells, 6> glued;
  const Voxels& voxels = ctx.voxels;
  for (std::size_t i = 0; i < voxels.filled.size(); ++i) {
    if (!voxels.filled[i]) continue;
    const glm::ivec3 body = voxels.cell(i);
    for (std::size_t s = 0; s < kFaceSteps.size(); ++s) {
      if (voxels.at(body + kFaceSteps[s])) continue;
      std::vector<uint32_t> beside = ctx.otherSheet(body, kFaceSteps[s]);
      if (!beside.empty()) glued[s][voxels.index(body + kFaceSteps[s])] = std::move(beside);
      std::vector<uint32_t> within = ctx.outerSheet(body, kFaceSteps[s]);
      if (!within.empty()) glued[s][i] = std::move(within);
    }
  }
  return glued;
}

// The part's stroke around the run's middle cell, or the cell nearest it where it can be
// placed; false where it can be placed nowhere.
bool strokeAroundTheRun(const Context& ctx, GluedPart& p, const std::vector<glm::ivec3>& run, const GluedCells& glued,
                        const std::vector<uint8_t>& near) {
  const int axis = axisOf(run[1] - run[0]);
  std::vector<glm::ivec3> nearMiddleFirst = run;
  const glm::ivec3 middle = run[run.size() / 2];
  const auto offMiddle = [&](const glm::ivec3& c) { return std::abs(c[axis] - middle[axis]) * 2 + (c[axis] < middle[axis]); };
  std::stable_sort(nearMiddleFirst.begin(), nearMiddleFirst.end(),
                   [&](const glm::ivec3& a, const glm::ivec3& b) { return offMiddle(a) < offMiddle(b); });
  for (const glm::ivec3& slot : nearMiddleFirst) {
    // The column cell's four sides around the axis must be free, so that the loop is on P.
    bool free = true;
    for (const glm::ivec3& side : kFaceSteps)
      if (axisOf(side) != axis && side != -p.away && ctx.voxels.at(slot + p.away + side)) free = false;
    if (!free) continue;
    double at = 0.0;
    const std::vector<uint32_t>& vertices = glued.at(ctx.voxels.index(slot));
    for (uint32_t v : vertices) at += ctx.local[v][axis] / double(vertices.size());
    p.loop = loopAround(ctx, near, slot, p.away, axis, at, p.loopVertices);
    if (!p.loop.meshPoints.empty()) return true;
  }
  return false;
}

// A run with no stroke of its own beside a part's slot, on the same side of the body, is the
// other half of that part across a cell boundary.
void widenBesideParts(std::vector<GluedPart>& parts, const std::vector<const Run*>& unplaced) {
  for (const Run* r : unplaced)
    for (GluedPart& p : parts) {
      if (p.away != kFaceSteps[r->step]) continue;
      const bool beside = std::any_of(r->cells.begin(), r->cells.end(), [&](const glm::ivec3& c) {
        return std::any_of(p.slot.begin(), p.slot.end(), [&](const glm::ivec3& d) {
          const glm::ivec3 off = glm::abs(c - d);
          return off.x + off.y + off.z == 1 && axisOf(c - d) != axisOf(p.away);
        });
      });
      if (beside) {
        widenSlot(p, r->cells);
        break;
      }
    }
}

}  // namespace

std::vector<GluedPart> findGluedParts(const Voxels& voxels, const TriangleMesh& mesh, const SurfaceGraph& graph,
                                      const SurfaceQuery& meshQuery, const LatticeFrame& frame,
                                      const GluedPartOptions& options) {
  CUBIST_ASSERT(graph.vertexCount() == mesh.positions.size(), "the surface graph is not of this mesh");
  Context ctx{voxels, mesh, meshQuery, frame, options, {}, {}, {}, BoundedSearch(graph)};
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
    ctx.local.push_back(frame.local(mesh.positions[v]));
    ctx.cellOfVertex.push_back(frame.cellOf(voxels, mesh.positions[v]));
    ctx.verticesIn[voxels.index(ctx.cellOfVertex.back())].push_back(v);
  }
  const std::array<GluedCells, 6> glued = gluedCells(ctx);
  // Runs with the most of another sheet first; a run whose part an earlier one has taken (the
  // same tail seen from another side, or its other half across a cell boundary) only widens
  // that one's slot when it lies on the same side of the body.
  std::vector<Run> runs;
  for (std::size_t s = 0; s < kFaceSteps.size(); ++s)
    for (std::vector<glm::ivec3>& cells : straightRuns(voxels, glued[s], kFaceSteps[s], options.minRun)) {
      std::size_t count = 0;
      for (const glm::ivec3& c : cells) count += glued[s].at(voxels.index(c)).size();
      runs.push_back({s, std::move(cells), count});
    }
  std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.vertices > b.vertices; });
  std::vector<GluedPart> parts;
  std::vector<int> takenBy(mesh.positions.size(), -1);
  std::vector<const Run*> unplaced;
  std::vector<uint8_t> near(mesh.positions.size(), 0);
  for (const Run& r : runs) {
    const glm::ivec3 away = kFaceSteps[r.step];
    // M's vertices within a cell of the run: the part's cross-section is a closed chain among
    // them, the body's are not; and a later run among the same vertices is the same part.
    const glm::ivec3 low = glm::min(r.cells.front(), r.cells.back()) - 1, high = glm::max(r.cells.front(), r.cells.back()) + 1;
    int taken = -1;
    for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::ivec3& c = ctx.cellOfVertex[v];
      near[v] = glm::all(glm::greaterThanEqual(c, low)) && glm::all(glm::lessThanEqual(c, high));
      if (near[v] && takenBy[v] >= 0) taken = takenBy[v];
    }
    if (taken >= 0) {
      if (parts[std::size_t(taken)].away == away) widenSlot(parts[std::size_t(taken)], r.cells);
      continue;
    }
    GluedPart p{away, r.cells, {}, {}, {}, {}, {}};
    for (const glm::ivec3& c : r.cells) p.column.push_back(c + away);
    if (!std::all_of(p.column.begin(), p.column.end(), [&](const glm::ivec3& c) {
          return glm::all(glm::greaterThanEqual(c, glm::ivec3(1))) && glm::all(glm::lessThan(c, voxels.dims - 1));
        }))
      continue;  // no room for a column inside the lattice's empty border
    if (!strokeAroundTheRun(ctx, p, r.cells, glued[r.step], near)) {
      unplaced.push_back(&r);
      continue;
    }
    const int axis = axisOf(r.cells[1] - r.cells[0]);
    const glm::ivec3 tipward = towardTheTip(ctx, graph, p.loopVertices, r.cells[1] - r.cells[0], axis);
    if (tipward == glm::ivec3(0)) continue;
    extendToTheBody(ctx, p, r.cells, tipward);
    for (uint32_t v = 0; v < mesh.positions.size(); ++v)
      if (near[v]) takenBy[v] = int(parts.size());
    parts.push_back(std::move(p));
  }
  widenBesideParts(parts, unplaced);
  return parts;
}

void separateGluedParts(Voxels& voxels, const std::vector<GluedPart>& parts, std::size_t beyondTip) {
  std::vector<uint8_t> kept(voxels.filled.size(), 0);
  std::vector<glm::ivec3> columns;
  for (const GluedPart& p : parts) {
    for (std::size_t k = 0; k < std::min(beyondTip, p.beyondTip.size()); ++k) {
      voxels.filled[voxels.index(p.beyondTip[k])] = 0;
      voxels.filled[voxels.index(p.beyondTip[k] + p.away)] = 1;
    }
    for (const glm::ivec3& c : p.slot) voxels.filled[voxels.index(c)] = 0;
    for (const glm::ivec3& c : p.column) {
      voxels.filled[voxels.index(c)] = kept[voxels.index(c)] = 1;
      columns.push_back(c);
    }
    for (const glm::ivec3& c : p.joins) voxels.filled[voxels.index(c)] = kept[voxels.index(c)] = 1;
  }
  // Where a column cell now meets a body cell only along an edge or at a corner (beside the
  // root of the part), the one body cell whose removal mends that block goes.
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (const glm::ivec3& c : columns)
      for (int b = 0; b < 8; ++b) {
        const glm::ivec3 corner = c - glm::ivec3(b & 1, (b >> 1) & 1, (b >> 2) & 1);
        if (!blockPieces(voxels, corner).split()) continue;
        for (int k = 0; k < 8; ++k) {
          const glm::ivec3 cell = corner + glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
          if (!voxels.at(cell) || kept[voxels.index(cell)]) continue;
          voxels.filled[voxels.index(cell)] = 0;
          if (!blockPieces(voxels, corner).split()) {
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
