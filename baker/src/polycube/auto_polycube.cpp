#include "cubist/baker/polycube/auto_polycube.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "cubist/baker/common/surface_graph.h"
#include "cubist/engine/error.h"
#include "cubist/baker/polycube/glued_parts.h"
#include "cubist/baker/polycube/voxel_simplify.h"
#include "cubist/baker/polycube/voxels.h"
#include "cubist/baker/strokes/tunnel_loops.h"

namespace cubist {
namespace {

// Labels the face-connected components of cells whose filled state is `state`.
std::vector<int> components(const Voxels& v, bool state, int& count) {
  std::vector<int> label(v.filled.size(), -1);
  count = 0;
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < v.filled.size(); ++s) {
    if ((v.filled[s] != 0) != state || label[s] >= 0) continue;
    label[s] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const glm::ivec3 c = v.cell(stack.back());
      stack.pop_back();
      for (const glm::ivec3& step : kFaceSteps) {
        const glm::ivec3 n = c + step;
        if (!v.inside(n)) continue;
        const std::size_t ni = v.index(n);
        if ((v.filled[ni] != 0) != state || label[ni] >= 0) continue;
        label[ni] = count;
        stack.push_back(ni);
      }
    }
    ++count;
  }
  return label;
}

// Keeps the largest filled piece and fills every empty region that does not reach the border.
void keepOnePieceWithoutCavities(Voxels& v) {
  int count = 0;
  std::vector<int> label = components(v, true, count);
  std::vector<std::size_t> size(std::size_t(count), 0);
  for (int l : label)
    if (l >= 0) ++size[std::size_t(l)];
  const int largest = int(std::max_element(size.begin(), size.end()) - size.begin());
  for (std::size_t i = 0; i < v.filled.size(); ++i) v.filled[i] = label[i] == largest ? 1 : 0;
  label = components(v, false, count);
  const int outside = label[0];  // cell (0,0,0) is in the empty border
  for (std::size_t i = 0; i < v.filled.size(); ++i)
    if (label[i] >= 0 && label[i] != outside) v.filled[i] = 1;
}

// One pass over every 2x2x2 block: where the filled cells or the empty cells of a block are
// not face-connected inside it, the surface is non-manifold at the block's centre vertex (or
// along one of its edges). Fills an empty cell joining two filled pieces, or else the
// smallest empty piece. Returns whether anything changed.
bool mendContacts(Voxels& v) {
  bool changed = false;
  for (int z = 0; z + 1 < v.dims.z; ++z)
    for (int y = 0; y + 1 < v.dims.y; ++y)
      for (int x = 0; x + 1 < v.dims.x; ++x) {
        const BlockPieces block = blockPieces(v, glm::ivec3(x, y, z));
        if (!block.split()) continue;
        const auto& [cells, full, label, pieces] = block;
        int fill = -1;
        if (pieces[1] > 1) {
          for (int b = 0; b < 8 && fill < 0; ++b) {
            if (full[std::size_t(b)]) continue;
            int first = -1;
            for (int axis = 0; axis < 3; ++axis) {
              const int n = b ^ (1 << axis);
              if (!full[std::size_t(n)]) continue;
              if (first < 0) first = label[std::size_t(n)];
              else if (label[std::size_t(n)] != first) fill = b;
            }
          }
          if (fill >= 0) {
            v.filled[v.index(cells[std::size_t(fill)])] = 1;
            changed = true;
            continue;
          }
        }
        // Diagonal filled cells with no empty cell between two of them, or split empties:
        // fill the smallest empty piece of the block.
        std::array<int, 8> size{};
        for (int b = 0; b < 8; ++b)
          if (!full[std::size_t(b)]) ++size[std::size_t(label[std::size_t(b)])];
        int smallest = -1;
        for (int id = 0; id < pieces[0]; ++id)
          if (smallest < 0 || size[std::size_t(id)] < size[std::size_t(smallest)]) smallest = id;
        for (int b = 0; b < 8; ++b)
          if (!full[std::size_t(b)] && label[std::size_t(b)] == smallest) v.filled[v.index(cells[std::size_t(b)])] = 1;
        changed = true;
      }
  return changed;
}

bool filledWithin(const Voxels& v, const glm::ivec3& c, int radius) {
  for (int dz = -radius; dz <= radius; ++dz)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx)
        if (v.at(c + glm::ivec3(dx, dy, dz))) return true;
  return false;
}

// Thin parts (ears, fingers) can fall between the cell centres: every vertex of M that has no
// filled cell among the 27 around it gets the cell it lies in, so the voxels reach it.
void coverVertices(Voxels& v, const TriangleMesh& mesh, const LatticeFrame& frame) {
  for (const glm::dvec3& p : mesh.positions) {
    const glm::ivec3 c = frame.cellOf(v, p);
    if (!filledWithin(v, c, 1)) v.filled[v.index(c)] = 1;
  }
}

// The cells M's surface passes through: its triangles sampled at under half a cell apart.
std::vector<uint8_t> cellsOnSurface(const Voxels& v, const TriangleMesh& mesh, const LatticeFrame& frame) {
  std::vector<uint8_t> onSurface(v.filled.size(), 0);
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    const int n = std::max(1, int(std::ceil(2.0 * longest / frame.cellSize)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const glm::dvec3 p = a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a);
        onSurface[v.index(frame.cellOf(v, p))] = 1;
      }
  }
  return onSurface;
}

// A part of M thinner than a cell and longer than two (legs) leaves vertices that no
// kept cell comes near: coverVertices gave them cells, but cells with no face contact to the
// body were dropped with every piece but the largest. Each vertex with no filled cell within
// `reach` cells instead gets the shortest face-connected run of cells that M's surface passes
// through from its own cell to the body, so the part becomes a column of cubes along M.
// Nearer parts are left to the map, whose coverage springs and capture reach them: joining
// every vertex with none within one cell re-rolls the polycube for short tips such as claws,
// and the new draw's map is worse (more folds, a larger distance).
// Returns whether any cell was filled.
bool connectThinParts(Voxels& v, const TriangleMesh& mesh, const std::vector<uint8_t>& onSurface,
                      const LatticeFrame& frame, int reach) {
  bool changed = false;
  std::vector<std::size_t> from(v.filled.size());
  std::vector<int> seenBy(v.filled.size(), -1);
  std::vector<std::size_t> queue;
  for (std::size_t vertex = 0; vertex < mesh.positions.size(); ++vertex) {
    const glm::ivec3 start = frame.cellOf(v, mesh.positions[vertex]);
    if (filledWithin(v, start, reach)) continue;
    const int stamp = int(vertex);
    queue.assign(1, v.index(start));
    seenBy[queue[0]] = stamp;
    std::size_t reached = SIZE_MAX;
    for (std::size_t head = 0; head < queue.size() && reached == SIZE_MAX; ++head) {
      const glm::ivec3 c = v.cell(queue[head]);
      for (const glm::ivec3& step : kFaceSteps) {
        const glm::ivec3 n = c + step;
        if (!v.inside(n)) continue;
        const std::size_t ni = v.index(n);
        if (v.filled[ni]) {
          reached = queue[head];
          break;
        }
        if (!onSurface[ni] || seenBy[ni] == stamp) continue;
        seenBy[ni] = stamp;
        from[ni] = queue[head];
        queue.push_back(ni);
      }
    }
    if (reached == SIZE_MAX) continue;  // no run along M to the body: a separate piece of M
    for (std::size_t i = reached;; i = from[i]) {
      v.filled[i] = 1;
      if (i == queue[0]) break;
    }
    changed = true;
  }
  return changed;
}

double surfaceArea(const TriangleMesh& m) {
  double area = 0.0;
  for (const auto& t : m.triangles)
    area += triangleArea(m, t);
  return area;
}

struct Attempt {
  bool valid = false;
  int genus = -1;
  std::size_t squares = 0;
  std::size_t corners = 0;  // irregular lattice vertices
  Polycube polycube;
  std::vector<ThinPartLoop> thinPartLoops;
  VoxelSimplifyResult simplified;
};

// Vertices of the polycube's surface whose valence is not 4: its corners that make irregular
// base vertices (the split's own vertices all have valence 4).
std::size_t irregularVertices(const PolycubeSurface& surface) {
  std::vector<int> valence(surface.mesh.positions.size(), 0);
  for (const auto& quad : surface.mesh.quads)
    for (uint32_t v : quad) ++valence[v];
  return std::size_t(std::count_if(valence.begin(), valence.end(), [](int k) { return k != 4; }));
}

Attempt attemptOf(const Voxels& v, const LatticeFrame& frame) {
  Attempt attempt;
  attempt.polycube.automatic = true;
  attempt.polycube.baseSplit = frame.baseSplit;
  attempt.polycube.cellSize = frame.cellSize;
  attempt.polycube.origin = frame.origin;
  attempt.polycube.rotation = frame.rotation;
  for (std::size_t i = 0; i < v.filled.size(); ++i)
    if (v.filled[i]) attempt.polycube.cells.push_back(v.cell(i));
  if (attempt.polycube.cells.empty()) return attempt;
  // Round-trip through the file format, so that a re-bake from the written file is identical.
  attempt.polycube = parsePolycube(polycubeJson(attempt.polycube), "automatic polycube");
  try {
    const PolycubeSurface surface = buildPolycubeSurface(attempt.polycube, "automatic polycube");
    attempt.valid = true;
    attempt.genus = surface.genus;
    attempt.squares = surface.squareAxis.size();
    attempt.corners = irregularVertices(surface);
  } catch (const InputError&) {
    attempt.valid = false;  // contacts the mending could not remove at this size
  }
  return attempt;
}

void mendAndKeepOnePiece(Voxels& v) {
  // Mending first joins the covering cells to the body through their edge and corner contacts.
  for (int pass = 0; pass < 64 && mendContacts(v); ++pass) {}
  keepOnePieceWithoutCavities(v);
  for (int pass = 0; pass < 64 && mendContacts(v); ++pass) keepOnePieceWithoutCavities(v);
}

// Whether the thin parts' strokes trace on M and on the polycube as strokes.json's are traced
// (snapStrokes), so that the automatic strokes never fail where a file's would be refused.
bool loopsSnap(const Attempt& attempt, const TriangleMesh& mesh) {
  StrokeFile file;
  for (const ThinPartLoop& loop : attempt.thinPartLoops)
    file.strokes.push_back({"thin part", true, false, loop.meshPoints, loop.polycubePoints});
  try {
    snapStrokes(file, mesh, triangulate(buildPolycubeSurface(attempt.polycube, "automatic polycube").mesh));
    return true;
  } catch (const InputError&) {
    return false;  // a loop that doubles back or overlaps itself
  }
}

// Glued parts separated (glued_parts.h) where that leaves a valid polycube of the mesh's genus
// in one piece; otherwise the voxels as they are.
Attempt separatedAttempt(const Voxels& v, const TriangleMesh& mesh, const SurfaceGraph& graph, const SurfaceQuery& query,
                         const LatticeFrame& frame, int genus) {
  const std::vector<GluedPart> parts = findGluedParts(v, mesh, graph, query, frame);
  if (parts.empty()) return attemptOf(v, frame);
  // A tip resting on the body through more cells than its end leaves a tunnel through the slot
  // (genus one higher): those cells go too, one at a time.
  for (std::size_t beyondTip = 0; beyondTip <= 3; ++beyondTip) {
    Voxels separated = v;
    separateGluedParts(separated, parts, beyondTip);
    const Voxels before = separated;
    keepOnePieceWithoutCavities(separated);
    if (separated.filled != before.filled) break;  // a column left hanging in the air
    Attempt attempt = attemptOf(separated, frame);
    if (!attempt.valid || attempt.genus < genus) break;
    if (attempt.genus > genus) continue;
    for (const GluedPart& p : parts) attempt.thinPartLoops.push_back(p.loop);
    if (loopsSnap(attempt, mesh)) return attempt;
    break;
  }
  return attemptOf(v, frame);
}

// The fraction of each cell inside M, from the parity votes at 3 x 3 x 3 points in it.
std::vector<float> occupancyOf(const Voxels& v, const SurfaceQuery& query, const LatticeFrame& frame) {
  constexpr int k = 3;
  const glm::ivec3 fine = k * v.dims;
  const std::vector<uint8_t> inside = voxelise(query, frame.origin, frame.cellSize / k, fine, frame.rotation);
  std::vector<float> occupancy(v.filled.size(), 0.0f);
  for (int z = 0; z < fine.z; ++z)
    for (int y = 0; y < fine.y; ++y)
      for (int x = 0; x < fine.x; ++x)
        if (inside[(std::size_t(z) * std::size_t(fine.y) + std::size_t(y)) * std::size_t(fine.x) + std::size_t(x)])
          occupancy[v.index(glm::ivec3(x / k, y / k, z / k))] += 1.0f / float(k * k * k);
  return occupancy;
}

// Simplifies `v` (voxel_simplify.h) where that keeps it a valid polycube of M's genus.
VoxelSimplifyResult simplify(Voxels& v, const TriangleMesh& mesh, const SurfaceQuery& query, const LatticeFrame& frame,
                             double tolerance, int genus) {
  const long irregularity = latticeIrregularity(v);
  const VoxelSimplifyResult unchanged{0, 0, irregularity, irregularity};
  if (tolerance <= 0.0) return unchanged;
  std::vector<uint8_t> vertexCells(v.filled.size(), 0);
  for (const glm::dvec3& p : mesh.positions) vertexCells[v.index(frame.cellOf(v, p))] = 1;
  Voxels simplified = v;
  const VoxelSimplifyResult result = simplifyVoxels(simplified, occupancyOf(v, query, frame), vertexCells, {tolerance});
  const Attempt attempt = attemptOf(simplified, frame);
  if (!attempt.valid || attempt.genus != genus) return unchanged;  // not expected of simple points
  v = std::move(simplified);
  return result;
}

// `graph`: M's edges where glued parts are separated (AutoPolycubeOptions::separateGluedParts).
// `simplifyTolerance`: VoxelSimplifyOptions::occupancyTolerance.
Attempt tryCellSize(const TriangleMesh& mesh, const SurfaceQuery& query, const SurfaceGraph* graph, double cellSize,
                    const glm::dmat3& rotation, int baseSplit, int genus, const AutoPolycubeOptions& options,
                    double simplifyTolerance) {
  std::vector<glm::dvec3> local;  // M in the lattice's frame
  for (const glm::dvec3& p : mesh.positions) local.push_back(glm::transpose(rotation) * p);
  const BoundingBox box = boundingBox(local);
  Voxels v;
  v.dims = glm::ivec3(glm::ceil((box.max - box.min) / cellSize)) + 2;
  const glm::dvec3 centre = 0.5 * (box.min + box.max);
  const glm::dvec3 origin = rotation * (centre - 0.5 * cellSize * glm::dvec3(v.dims));
  v.filled = voxelise(query, origin, cellSize, v.dims, rotation);
  const LatticeFrame frame{origin, cellSize, rotation, baseSplit};
  coverVertices(v, mesh, frame);
  mendAndKeepOnePiece(v);
  const int reach = options.thinPartReach;
  const std::vector<uint8_t> onSurface = reach > 0 ? cellsOnSurface(v, mesh, frame) : std::vector<uint8_t>{};
  for (int round = 0; round < 4 && reach > 0 && connectThinParts(v, mesh, onSurface, frame, reach); ++round)
    mendAndKeepOnePiece(v);
  Attempt attempt = graph ? separatedAttempt(v, mesh, *graph, query, frame, genus) : attemptOf(v, frame);
  if (!attempt.valid || simplifyTolerance <= 0.0) {
    attempt.simplified = simplify(v, mesh, query, frame, 0.0, genus);
    return attempt;
  }
  // The simplification comes last, on the cells as they are written unsimplified (thin parts'
  // columns included), so that the map made on those can be carried to the simplified ones.
  Voxels separated;
  separated.dims = v.dims;
  separated.filled.assign(v.filled.size(), 0);
  for (const glm::ivec3& c : attempt.polycube.cells) separated.filled[separated.index(c)] = 1;
  const Voxels unsimplifiedVoxels = separated;
  attempt.simplified = simplify(separated, mesh, query, frame, simplifyTolerance, genus);
  if (attempt.simplified.filledCells + attempt.simplified.emptiedCells == 0) return attempt;
  const Polycube unsimplified = attempt.polycube;
  attempt.polycube = attemptOf(separated, frame).polycube;
  for (std::size_t i = 0; i < separated.filled.size(); ++i) {
    if (unsimplifiedVoxels.filled[i] && !separated.filled[i]) attempt.polycube.unsimplifiedAdd.push_back(separated.cell(i));
    if (!unsimplifiedVoxels.filled[i] && separated.filled[i]) attempt.polycube.unsimplifiedRemove.push_back(separated.cell(i));
  }
  attempt.squares = buildPolycubeSurface(attempt.polycube, "automatic polycube").squareAxis.size();
  attempt.polycube = parsePolycube(polycubeJson(attempt.polycube), "automatic polycube");
  CUBIST_ASSERT(unsimplifiedPolycube(attempt.polycube).cells == unsimplified.cells,
                "the unsimplified polycube is rebuilt from the simplified one's file as it was");
  return attempt;
}

}  // namespace

glm::dmat3 principalAxes(const TriangleMesh& mesh) {
  // Covariance of the surface (triangle centroids weighted by area).
  double total = 0.0;
  glm::dvec3 mean(0.0);
  std::vector<std::pair<double, glm::dvec3>> samples;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const double area = triangleArea(a, b, c);
    samples.push_back({area, (a + b + c) / 3.0});
    total += area;
    mean += area * samples.back().second;
  }
  mean /= total;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& [area, p] : samples) {
    const Eigen::Vector3d d(p.x - mean.x, p.y - mean.y, p.z - mean.z);
    covariance += area * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  glm::dmat3 axes(1.0);
  for (int k = 0; k < 2; ++k) {  // eigenvalues ascend: the largest first
    const Eigen::Vector3d e = solver.eigenvectors().col(2 - k);
    glm::dvec3 axis(e.x(), e.y(), e.z());
    int largest = 0;
    for (int d = 1; d < 3; ++d)
      if (std::abs(axis[d]) > std::abs(axis[largest])) largest = d;
    if (axis[largest] < 0.0) axis = -axis;
    axes[k] = glm::normalize(axis);
  }
  axes[2] = glm::cross(axes[0], axes[1]);  // right-handed
  return axes;
}

std::vector<uint8_t> voxelise(const SurfaceQuery& query, const glm::dvec3& origin, double cellSize,
                              const glm::ivec3& dims, const glm::dmat3& rotation) {
  const std::size_t count = std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
  std::vector<uint8_t> votes(count, 0);
  // Offsets off the cell centres, so that columns miss the edges of lattice-aligned meshes.
  const std::array<double, 2> jitter = {0.0123 * cellSize, 0.0071 * cellSize};
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const glm::dvec3 direction = rotation[axis];  // the lattice's axis, a column
    std::vector<double> hits;
    for (int j = 0; j < dims[a]; ++j)
      for (int k = 0; k < dims[b]; ++k) {
        glm::dvec3 offset(0.0);  // from the origin, in the lattice's frame
        offset[a] = (j + 0.5) * cellSize + jitter[0];
        offset[b] = (k + 0.5) * cellSize + jitter[1];
        offset[axis] = -cellSize;
        const glm::dvec3 start = origin + rotation * offset;
        hits.clear();
        double t = 0.0;
        while (const auto hit = query.intersect(start, direction, t)) {
          hits.push_back(hit->t);
          // Past this crossing (once, also where the ray grazes an edge): Embree intersects in
          // float, so the step must exceed float precision at this distance.
          t = hit->t + 1e-5 * (cellSize + hit->t);
          CUBIST_ASSERT(hits.size() < 100000, "a voxel column crossed the mesh implausibly often");
        }
        std::size_t crossed = 0;
        for (int i = 0; i < dims[axis]; ++i) {
          const double at = (i + 1.5) * cellSize;  // the cell centre, from `start`
          while (crossed < hits.size() && hits[crossed] < at) ++crossed;
          if (crossed % 2 == 0) continue;
          glm::ivec3 c;
          c[axis] = i;
          c[a] = j;
          c[b] = k;
          ++votes[(std::size_t(c.z) * std::size_t(dims.y) + std::size_t(c.y)) * std::size_t(dims.x) + std::size_t(c.x)];
        }
      }
  }
  for (uint8_t& vote : votes) vote = vote >= 2 ? 1 : 0;
  return votes;
}

std::string polycubeJson(const Polycube& polycube) {
  char head[256];
  std::snprintf(head, sizeof head, "{\n  \"format\": \"cubist-polycube\", \"version\": 1,\n  \"cell_size\": %.17g, \"origin\": [%.17g, %.17g, %.17g],\n",
                polycube.cellSize, polycube.origin.x, polycube.origin.y, polycube.origin.z);
  std::string out = head;
  if (polycube.automatic) out += "  \"automatic\": true,\n";
  if (polycube.baseSplit != 1) out += "  \"base_split\": " + std::to_string(polycube.baseSplit) + ",\n";
  if (polycube.rotation != glm::dmat3(1.0)) {
    const glm::dmat3& r = polycube.rotation;  // written by rows; glm indexes [column][row]
    char text[320];
    std::snprintf(text, sizeof text,
                  "  \"rotation\": [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g]],\n", r[0][0],
                  r[1][0], r[2][0], r[0][1], r[1][1], r[2][1], r[0][2], r[1][2], r[2][2]);
    out += text;
  }
  out += "  \"cells\": [";
  for (std::size_t i = 0; i < polycube.cells.size(); ++i) {
    const glm::ivec3& c = polycube.cells[i];
    char text[48];
    std::snprintf(text, sizeof text, "%s[%d,%d,%d]", i == 0 ? "\n    " : (i % 8 == 0 ? ",\n    " : ", "), c.x, c.y, c.z);
    out += text;
  }
  out += "\n  ]";
  if (hasUnsimplified(polycube)) {
    const auto list = [](const std::vector<glm::ivec3>& cells) {
      std::string text = "[";
      for (std::size_t i = 0; i < cells.size(); ++i)
        text += (i == 0 ? "" : ", ") + std::string("[") + std::to_string(cells[i].x) + "," +
                std::to_string(cells[i].y) + "," + std::to_string(cells[i].z) + "]";
      return text + "]";
    };
    out += ",\n  \"unsimplified\": {\n    \"add_cells\": " + list(polycube.unsimplifiedAdd) +
           ",\n    \"remove_cells\": " + list(polycube.unsimplifiedRemove) + "\n  }";
  }
  out += "\n}\n";
  return out;
}

namespace {

// The cell size whose voxelisation has M's genus and about `targetSquares` squares, at one base
// split; `best` has no cells where no size within the attempts has the genus.
struct CellSizeSearch {
  AutoPolycube best;
  double cellSize = 0.0;
  int lastGenus = -1;
};

CellSizeSearch searchCellSize(const TriangleMesh& mesh, const SurfaceQuery& query, const SurfaceGraph* graph,
                              const glm::dmat3& rotation, int genus, const AutoPolycubeOptions& options,
                              int targetSquares, int baseSplit) {
  // A voxel surface has about 1.4 times the area of the smooth one it approximates.
  double cellSize = std::sqrt(1.4 * surfaceArea(mesh) / double(targetSquares));
  CellSizeSearch search;
  double bestError = std::numeric_limits<double>::infinity();
  // The cell size is chosen from the voxelisation as it is, so that simplifying never moves
  // the lattice: only the chosen size's voxels are simplified.
  for (int attempt = 1; attempt <= options.maxAttempts; ++attempt) {
    const Attempt a = tryCellSize(mesh, query, graph, cellSize, rotation, baseSplit, genus, options, 0.0);
    search.lastGenus = a.genus;
    if (!a.valid || a.genus != genus) {
      cellSize *= 0.85;  // finer cells keep thin parts and narrow tunnels
      continue;
    }
    const double ratio = double(a.squares) / double(targetSquares);
    const double error = std::abs(std::log(ratio));
    if (error < bestError) {
      bestError = error;
      search.cellSize = cellSize;
      AutoPolycube& kept = search.best;
      kept.polycube = a.polycube;
      kept.json = polycubeJson(a.polycube);
      kept.squares = a.squares;
      kept.corners = a.corners;
      kept.attempts = attempt;
      kept.thinPartLoops = a.thinPartLoops;
      kept.irregularity = a.simplified.irregularityBefore;
    }
    if (error < std::log(1.25)) break;
    cellSize *= std::sqrt(ratio);
  }
  return search;
}

// The base split the corner budget picks (AutoPolycubeOptions::maxCorners): the first k whose
// voxelisation is within it, else the one with the fewest corners.
CellSizeSearch searchBaseSplit(const TriangleMesh& mesh, const SurfaceQuery& query, const SurfaceGraph* graph,
                               const glm::dmat3& rotation, int genus, const AutoPolycubeOptions& options) {
  std::vector<SplitCandidate> considered;
  CellSizeSearch chosen;
  const int maxSplit = options.maxCorners > 0 ? options.maxBaseSplit : 1;
  for (int k = 1; k <= maxSplit; ++k) {
    const int target = int(std::lround(double(options.targetSquares) / double(k * k)));
    if (k > 1 && target < options.minSquares) break;
    CellSizeSearch search = searchCellSize(mesh, query, graph, rotation, genus, options, target, k);
    considered.push_back({k, target, search.best.squares, search.best.corners});
    if (search.best.polycube.cells.empty()) {
      if (k == 1) chosen = std::move(search);  // its error names the genus reached
      continue;
    }
    const bool better = chosen.best.polycube.cells.empty() || search.best.corners < chosen.best.corners;
    if (better) chosen = std::move(search);
    if (chosen.best.corners <= std::size_t(std::max(options.maxCorners, 0)) || options.maxCorners <= 0) break;
  }
  chosen.best.splitsConsidered = std::move(considered);
  return chosen;
}

}  // namespace

AutoPolycube buildAutomaticPolycube(const TriangleMesh& mesh, const SurfaceQuery& query, int genus,
                                    const AutoPolycubeOptions& options) {
  if (options.targetSquares < 6)
    throw InputError("--base-faces " + std::to_string(options.targetSquares) + " is too few; give at least 6");
  const glm::dmat3 rotation = options.alignPrincipalAxes ? principalAxes(mesh) : glm::dmat3(1.0);
  const std::optional<SurfaceGraph> graph =
      options.separateGluedParts ? std::optional<SurfaceGraph>(std::in_place, mesh) : std::nullopt;
  CellSizeSearch search = searchBaseSplit(mesh, query, graph ? &*graph : nullptr, rotation, genus, options);
  AutoPolycube& best = search.best;
  if (best.polycube.cells.empty())
    throw InputError("could not build a polycube of the mesh's genus " + std::to_string(genus) +
                     " by voxelising it (the last try had genus " + std::to_string(search.lastGenus) +
                     "); give more --base-faces so that thin parts and narrow tunnels survive, or give --polycube");
  const int split = best.polycube.baseSplit;
  double tolerance = options.simplifyTolerance;
  for (int attempt = 0; tolerance > 0.0 && attempt < options.simplifyTries; ++attempt, tolerance *= 0.5) {
    const Attempt a = tryCellSize(mesh, query, graph ? &*graph : nullptr, search.cellSize, rotation, split, genus,
                                  options, tolerance);
    if (!a.valid || a.genus != genus || !hasUnsimplified(a.polycube)) break;  // fewer changes from here on
    CUBIST_ASSERT(unsimplifiedPolycube(a.polycube).cells == best.polycube.cells,
                  "every simplification is of the polycube kept unsimplified");
    if (!best.simplifications.empty() && best.simplifications.back().polycube.cells == a.polycube.cells) continue;
    best.simplifications.push_back({tolerance, a.polycube, polycubeJson(a.polycube), a.squares,
                                    a.simplified.filledCells + a.simplified.emptiedCells,
                                    a.simplified.irregularityAfter});
  }
  return best;
}

std::array<StrokeControlPoint, 2> automaticControlPoints(const TriangleMesh& mesh, const TriangleMesh& polycubeTriangles,
                                                         int genus, const glm::dmat3& rotation,
                                                         ControlPointPlacement placement) {
  CUBIST_ASSERT(genus > 0, "control points are for meshes with handles");
  std::vector<glm::dvec3> local;
  for (const glm::dvec3& p : mesh.positions) local.push_back(glm::transpose(rotation) * p);
  const BoundingBox box = boundingBox(local);
  const glm::dvec3 extent = box.max - box.min;
  std::array<int, 3> axes{0, 1, 2};  // longest first, ties in x, y, z order
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return extent[a] > extent[b]; });
  const SurfaceQuery onPolycube(polycubeTriangles);
  const glm::dvec3 centre = 0.5 * (box.min + box.max);
  const auto atEnds = [&](int axis) {
    const double band = placement == ControlPointPlacement::EndMiddle ? 0.02 * extent[axis] : 0.0;
    const auto offAxis = [&](uint32_t v) {
      glm::dvec3 d = local[v] - centre;
      d[axis] = 0.0;
      return glm::length(d);
    };
    uint32_t low = kNone, high = kNone;
    for (uint32_t v = 0; v < mesh.positions.size(); ++v) {
      if (band == 0.0) {  // the first outermost vertex
        if (low == kNone || local[v][axis] < local[low][axis]) low = v;
        if (high == kNone || local[v][axis] > local[high][axis]) high = v;
        continue;
      }
      if (local[v][axis] <= box.min[axis] + band && (low == kNone || offAxis(v) < offAxis(low))) low = v;
      if (local[v][axis] >= box.max[axis] - band && (high == kNone || offAxis(v) < offAxis(high))) high = v;
    }
    std::array<StrokeControlPoint, 2> points;
    for (int c = 0; c < 2; ++c) {
      points[std::size_t(c)].mesh = mesh.positions[c == 0 ? low : high];
      points[std::size_t(c)].polycube = onPolycube.closestPoint(points[std::size_t(c)].mesh)->point;
    }
    return points;
  };
  // The first axis whose field gives tunnel loops that match one to one by place; failing
  // all, the longest axis's, whose error the bake then reports as its own.
  TunnelStrokeOptions options;
  options.loops.controlPointsGiven = false;
  for (int axis : axes) {
    const std::array<StrokeControlPoint, 2> points = atEnds(axis);
    StrokeFile trial;
    trial.controlPoints.assign(points.begin(), points.end());
    try {
      addTunnelStrokes(trial, mesh, polycubeTriangles, genus, "automatic strokes", options);
      return points;
    } catch (const InputError&) {
    }
  }
  return atEnds(axes.front());
}

AutoStrokes automaticStrokes(const TriangleMesh& mesh, const TriangleMesh& polycubeTriangles, int genus,
                             const glm::dmat3& rotation, const std::vector<ThinPartLoop>& thinPartLoops,
                             ControlPointPlacement placement) {
  const auto point = [](const glm::dvec3& q) {
    char text[128];
    std::snprintf(text, sizeof text, "[%.17g, %.17g, %.17g]", q.x, q.y, q.z);
    return std::string(text);
  };
  std::string controls;
  if (genus > 0) {
    const std::array<StrokeControlPoint, 2> chosen = automaticControlPoints(mesh, polycubeTriangles, genus, rotation, placement);
    for (const StrokeControlPoint& c : chosen)
      controls += std::string(controls.empty() ? "\n    " : ",\n    ") + "{\"mesh\": " + point(c.mesh) +
                  ", \"polycube\": " + point(c.polycube) + "}";
  }
  std::string strokes;
  for (std::size_t k = 0; k < thinPartLoops.size(); ++k) {
    const auto points = [&](const std::vector<glm::dvec3>& ps) {
      std::string out;
      for (std::size_t i = 0; i < ps.size(); ++i) out += (i == 0 ? "" : ", ") + point(ps[i]);
      return out;
    };
    strokes += std::string(k == 0 ? "\n    " : ",\n    ") + "{\"name\": \"thin part " + std::to_string(k + 1) +
               "\", \"closed\": true,\n     \"mesh\": [" + points(thinPartLoops[k].meshPoints) +
               "],\n     \"polycube\": [" + points(thinPartLoops[k].polycubePoints) + "]}";
  }
  AutoStrokes out;
  out.json = "{\n  \"format\": \"cubist-strokes\", \"version\": 1,\n  \"control_points\": [" +
             controls + (controls.empty() ? "" : "\n  ") + "],\n  \"strokes\": [" + strokes + (strokes.empty() ? "" : "\n  ") +
             "]\n}\n";
  out.file = parseStrokes(out.json, "automatic strokes");
  return out;
}

}  // namespace cubist
