// The bake's heat maps and worst places (heat_maps.h).
#include "cubist/baker/displacement/heat_maps.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <numeric>

#include <glm/geometric.hpp>

#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/displacement/tile_packing.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

constexpr std::size_t kAngle = static_cast<std::size_t>(HeatMeasure::Angle);
constexpr std::size_t kArea = static_cast<std::size_t>(HeatMeasure::Area);
constexpr std::size_t kDistance = static_cast<std::size_t>(HeatMeasure::Distance);

// The paper's area measure of a log2 area ratio.
double areaMeasure(double logArea) {
  const double r = std::exp2(logArea);
  return 0.5 * (r + 1.0 / r);
}

// The worse of two values of a measure: the larger, or for log2 areas the farther from 0.
float worse(bool signedMagnitude, float a, float b) {
  if (signedMagnitude) return std::fabs(b) > std::fabs(a) ? b : a;
  return std::max(a, b);
}

FaceTiles emptyTiles(std::size_t faces, uint32_t r, float value) {
  FaceTiles t;
  t.size = r;
  t.channels = 1;
  t.data.assign(faces * (r + 1) * (r + 1), value);
  return t;
}

// A place-candidate: its value for ordering (larger is worse), and where it is.
struct Candidate {
  double key;
  std::size_t index;
};

// The first `count` candidates in order of key (then index, for the same list on every run)
// that lie at least `separation` from those taken before them; position(index) on M.
template <class Position>
std::vector<std::size_t> pickWorst(std::vector<Candidate> candidates, std::size_t count, double separation,
                                   const Position& position) {
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.key != b.key ? a.key > b.key : a.index < b.index;
  });
  std::vector<std::size_t> picked;
  std::vector<glm::dvec3> at;
  for (const Candidate& c : candidates) {
    if (picked.size() == count) break;
    const glm::dvec3 p = position(c.index);
    if (std::any_of(at.begin(), at.end(), [&](const glm::dvec3& q) { return glm::distance(p, q) < separation; }))
      continue;
    picked.push_back(c.index);
    at.push_back(p);
  }
  return picked;
}

// Per dense vertex its distance (object units) and where on M it is measured: the vertex's
// own closest point, or a sample attributed to it that lies farther.
struct VertexDistance {
  double value = -1.0;
  glm::dvec3 onMesh{0.0};
  bool meshToSurface = false;
};

std::vector<VertexDistance> denseVertexDistances(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                                 const QuadMesh& dense, double diagonal) {
  const auto& x = dense.positions;
  std::vector<VertexDistance> out(x.size());
  // The vertices themselves, to M.
#pragma omp parallel
  {
    CoherentClosestPoint closest(meshQuery, diagonal);
#pragma omp for schedule(static)
    for (std::size_t v = 0; v < x.size(); ++v) {
      const SurfacePoint p = closest(x[v]);
      out[v] = {p.distance, p.point, false};
    }
  }
  // The quads' centres and edge midpoints (the report's other samples), each to its nearest corner.
  struct QuadSample {
    double value = -1.0;
    glm::dvec3 onMesh{0.0};
    uint32_t vertex = 0;
  };
  std::vector<QuadSample> quadBest(dense.quads.size());
#pragma omp parallel
  {
    CoherentClosestPoint closest(meshQuery, diagonal);
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < dense.quads.size(); ++q) {
      const std::array<glm::dvec3, 4> samples = quadDistanceSamples(dense, q);
      for (std::size_t s = 1; s < samples.size(); ++s) {
        uint32_t nearest = dense.quads[q][0];
        for (const uint32_t c : dense.quads[q])
          if (glm::distance(x[c], samples[s]) < glm::distance(x[nearest], samples[s])) nearest = c;
        // A sample no farther than its corner's own distance changes nothing: no search.
        if (closest.distanceBound(samples[s]) <= std::max(out[nearest].value, quadBest[q].value)) continue;
        const SurfacePoint p = closest(samples[s]);
        if (p.distance <= std::max(out[nearest].value, quadBest[q].value)) continue;
        quadBest[q] = {p.distance, p.point, nearest};
      }
    }
  }
  for (const QuadSample& s : quadBest)
    if (s.value > out[s.vertex].value) out[s.vertex] = {s.value, s.onMesh, false};
  // M's samples (vertices, then triangle centroids) to the surface, each to the nearest vertex
  // of the dense quad its closest point lies in.
  const SurfaceQuery denseQuery(dense, BvhQuality::quick);
  const std::size_t samples = mesh.positions.size() + mesh.triangles.size();
  std::vector<std::pair<double, uint32_t>> meshBest(samples);
#pragma omp parallel
  {
    CoherentClosestPoint closest(denseQuery, diagonal);
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < samples; ++i) {
      const glm::dvec3 p = meshDistanceSample(mesh, i);
      const SurfacePoint hit = closest(p);
      const auto& quad = dense.quads[hit.triangle / 2];
      uint32_t nearest = quad[0];
      for (const uint32_t c : quad)
        if (glm::distance(x[c], hit.point) < glm::distance(x[nearest], hit.point)) nearest = c;
      meshBest[i] = {hit.distance, nearest};
    }
  }
  for (std::size_t i = 0; i < samples; ++i) {
    const auto [value, vertex] = meshBest[i];
    if (value > out[vertex].value) out[vertex] = {value, meshDistanceSample(mesh, i), true};
  }
  return out;
}

// Every fine texel the worst of those within `half` texels of it (along u and v, inside the face).
void poolFace(FaceTiles& tiles, std::size_t face, uint32_t half, bool signedMagnitude) {
  if (half == 0) return;
  const uint32_t r = tiles.size;
  std::vector<float> in(tiles.at(face, 0, 0), tiles.at(face, 0, 0) + std::size_t(r + 1) * (r + 1));
  std::vector<float> rows(in.size());
  for (uint32_t j = 0; j <= r; ++j)
    for (uint32_t i = 0; i <= r; ++i) {
      float w = in[j * (r + 1) + i];
      for (uint32_t k = i > half ? i - half : 0; k <= std::min(r, i + half); ++k)
        w = worse(signedMagnitude, w, in[j * (r + 1) + k]);
      rows[j * (r + 1) + i] = w;
    }
  for (uint32_t j = 0; j <= r; ++j)
    for (uint32_t i = 0; i <= r; ++i) {
      float w = rows[j * (r + 1) + i];
      for (uint32_t k = j > half ? j - half : 0; k <= std::min(r, j + half); ++k)
        w = worse(signedMagnitude, w, rows[k * (r + 1) + i]);
      *tiles.at(face, i, j) = w;
    }
}

// Every group of shared texels (sharedTexelGroups) set to the group's worst value, so a face
// beside a bad place shows it on their common edge and the largest texel survives the sharing.
void shareWorst(const QuadMesh& base, FaceTiles& tiles, bool signedMagnitude) {
  for (const std::vector<SharedTexel>& group : sharedTexelGroups(base, tiles.size)) {
    float w = *tiles.at(group.front().face, group.front().i, group.front().j);
    for (const SharedTexel& t : group) w = worse(signedMagnitude, w, *tiles.at(t.face, t.i, t.j));
    for (const SharedTexel& t : group) *tiles.at(t.face, t.i, t.j) = w;
  }
}

// Per texel the worst grid quad touching its footprint, for angle and area.
void distortionTexels(const QuadMesh& base, uint32_t r, uint32_t g, const std::vector<GridQuadDistortion>& quads,
                      HeatMapResult& heat) {
  const std::size_t faces = base.quads.size();
  heat.texels[kAngle] = emptyTiles(faces, r, 1.0f);
  heat.texels[kArea] = emptyTiles(faces, r, 0.0f);
  const double ratio = double(g) / double(r);  // grid quads per texel
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < faces; ++f)
    for (uint32_t j = 0; j <= r; ++j)
      for (uint32_t i = 0; i <= r; ++i) {
        const auto range = [&](uint32_t t) {
          const int lo = int(std::floor((double(t) - 0.5) * ratio)), hi = int(std::ceil((double(t) + 0.5) * ratio)) - 1;
          return std::pair(uint32_t(std::clamp(lo, 0, int(g) - 1)), uint32_t(std::clamp(hi, 0, int(g) - 1)));
        };
        const auto [i0, i1] = range(i);
        const auto [j0, j1] = range(j);
        float angle = 1.0f, area = 0.0f;
        for (uint32_t b = j0; b <= j1; ++b)
          for (uint32_t a = i0; a <= i1; ++a) {
            const GridQuadDistortion& d = quads[(f * g + b) * g + a];
            angle = std::max(angle, d.angle);
            area = worse(true, area, d.logArea);
          }
        *heat.texels[kAngle].at(f, i, j) = angle;
        *heat.texels[kArea].at(f, i, j) = area;
      }
  shareWorst(base, heat.texels[kAngle], false);
  shareWorst(base, heat.texels[kArea], true);
}

// Largest, mean, histogram and worst places of one distortion measure (angle or area).
HeatMeasureSummary summariseDistortion(std::size_t m, const std::vector<GridQuadDistortion>& quads, uint32_t g,
                                       const GridSurface& grid, const MapSamples& map, const SurfaceQuery& meshQuery,
                                       const HeatMapOptions& options, double separation) {
  const auto quadCentre = [&](std::size_t q) {
    glm::dvec3 c(0.0);
    for (const uint32_t v : grid.domain.quads[q]) c += map.position[v];
    return 0.25 * c;
  };
  HeatMeasureSummary s;
  std::vector<Candidate> candidates(quads.size());
  double sum = 0.0;
  for (std::size_t q = 0; q < quads.size(); ++q) {
    const double value = m == kAngle ? double(quads[q].angle) : areaMeasure(quads[q].logArea);
    candidates[q] = {value, q};
    sum += value;
    s.largest = std::max(s.largest, value);
  }
  s.mean = quads.empty() ? 0.0 : sum / double(quads.size());
  s.histogram.edges = m == kAngle ? std::vector<double>{1.0, 1.05, 1.1, 1.15, 1.2, 1.3, 1.5, 2.0}
                                  : std::vector<double>{0.0, 0.5, 0.71, 0.84, 0.93, 1.07, 1.19, 1.41, 2.0};
  s.histogram.counts.assign(s.histogram.edges.size(), 0);
  for (const GridQuadDistortion& d : quads) {
    const double v = m == kAngle ? double(d.angle) : std::exp2(double(d.logArea));
    const auto bin = std::upper_bound(s.histogram.edges.begin(), s.histogram.edges.end(), v);
    ++s.histogram.counts[std::size_t(std::max<std::ptrdiff_t>(bin - s.histogram.edges.begin() - 1, 0))];
  }
  for (const std::size_t q : pickWorst(std::move(candidates), options.worstPlaces, separation, quadCentre)) {
    WorstPlace p;
    p.measure = HeatMeasure(m);
    p.value = m == kAngle ? double(quads[q].angle) : areaMeasure(quads[q].logArea);
    p.areaRatio = m == kArea ? std::exp2(double(quads[q].logArea)) : 1.0;
    const std::optional<SurfacePoint> onMesh = meshQuery.closestPoint(quadCentre(q));
    p.position = onMesh ? onMesh->point : quadCentre(q);
    p.face = uint32_t(q / (std::size_t(g) * g));
    const std::size_t inFace = q % (std::size_t(g) * g);
    p.uv = {(double(inFace % g) + 0.5) / g, (double(inFace / g) + 0.5) / g};
    s.worst.push_back(p);
  }
  return s;
}

// Per dense vertex, both directions: the texels, and the summary with its worst places.
void distanceHeat(const QuadMesh& base, const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                  const HeatDenseSurface& dense, const HeatMapOptions& options, double diagonal, double separation,
                  HeatMapResult& heat) {
  const uint32_t r = dense.resolution;
  const std::vector<VertexDistance> vertex = denseVertexDistances(mesh, meshQuery, dense.mesh, diagonal);
  heat.texels[kDistance] = emptyTiles(base.quads.size(), r, 0.0f);
  std::vector<std::size_t> firstTexel(vertex.size(), std::numeric_limits<std::size_t>::max());
  for (std::size_t k = 0; k < dense.texelVertex.size(); ++k) {
    const uint32_t v = dense.texelVertex[k];
    heat.texels[kDistance].data[k] = float(vertex[v].value / diagonal);
    firstTexel[v] = std::min(firstTexel[v], k);
  }
  shareWorst(base, heat.texels[kDistance], false);  // identical already where the surface is watertight
  HeatMeasureSummary& s = heat.summary[kDistance];
  std::vector<Candidate> candidates;
  candidates.reserve(vertex.size());
  double sum = 0.0;
  for (std::size_t v = 0; v < vertex.size(); ++v) {
    candidates.push_back({vertex[v].value, v});
    sum += vertex[v].value / diagonal;
    s.largest = std::max(s.largest, vertex[v].value / diagonal);
  }
  s.mean = vertex.empty() ? 0.0 : sum / double(vertex.size());
  const std::size_t perFace = std::size_t(r + 1) * (r + 1);
  for (const std::size_t v : pickWorst(std::move(candidates), options.worstPlaces, separation,
                                       [&](std::size_t v) { return vertex[v].onMesh; })) {
    WorstPlace p;
    p.measure = HeatMeasure::Distance;
    p.value = vertex[v].value / diagonal;
    p.meshToSurface = vertex[v].meshToSurface;
    p.position = vertex[v].onMesh;
    const std::size_t k = firstTexel[v];
    p.face = uint32_t(k / perFace);
    p.uv = {double(k % perFace % (r + 1)) / r, double(k % perFace / (r + 1)) / r};
    s.worst.push_back(p);
  }
}

}  // namespace

HeatMapResult measureHeatMaps(const QuadMesh& base, const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                              const GridSurface& grid, const MapSamples& map, const HeatDenseSurface& dense,
                              const HeatMapOptions& options) {
  const std::size_t faces = base.quads.size();
  const uint32_t r = dense.resolution;
  const uint32_t g = uint32_t(grid.resolution);
  CUBIST_ASSERT(grid.domain.quads.size() == faces * g * g, "the grid's base faces are the base mesh's quads");
  CUBIST_ASSERT(dense.texelVertex.size() == faces * (r + 1) * (r + 1), "the dense surface has every face's texels");
  const double diagonal = boundingBox(mesh.positions).diagonal();
  const double separation = options.placeSeparation * diagonal;
  HeatMapResult heat;
  const std::vector<GridQuadDistortion> quads = gridQuadDistortion(mesh, grid, map, kHeatFoldedAngle);
  distortionTexels(base, r, g, quads, heat);
  for (const std::size_t m : {kAngle, kArea})
    heat.summary[m] = summariseDistortion(m, quads, g, grid, map, meshQuery, options, separation);
  distanceHeat(base, mesh, meshQuery, dense, options, diagonal, separation, heat);
  return heat;
}

AssetHeatMaps encodeHeatMaps(const QuadMesh& base, const HeatMapResult& heat, const std::vector<uint32_t>& sizes,
                             const HeatMapOptions& options) {
  AssetHeatMaps out;
  const double steps[kHeatMeasures] = {options.angleStep, options.areaStep, options.distanceStep};
  for (std::size_t m = 0; m < kHeatMeasures; ++m) {
    FaceTiles tiles = heat.texels[m];
    for (std::size_t f = 0; f < sizes.size(); ++f) {
      CUBIST_ASSERT(sizes[f] <= tiles.size && tiles.size % sizes[f] == 0, "tile sizes divide the fine size");
      poolFace(tiles, f, tiles.size / sizes[f] / 2, m == kArea);
    }
    for (float& v : tiles.data) v = std::clamp(v, kHeatRangeLow[m], kHeatRangeHigh[m]);
    shareWorst(base, tiles, m == kArea);
    out.sets[m] = encodeTileSet(buildTileChains(base, tiles, sizes), steps[m]).set;
  }
  return out;
}

namespace {

std::string describePlace(const WorstPlace& p) {
  char text[320];
  std::snprintf(text, sizeof(text), "(%.4g, %.4g, %.4g), base face %u, polycube cell [%d, %d, %d]", p.position.x,
                p.position.y, p.position.z, p.face, p.cell.x, p.cell.y, p.cell.z);
  std::string out = text;
  if (p.nearestStroke) {
    std::snprintf(text, sizeof(text), ", %.3g of the diagonal from stroke '%s'", p.strokeDistance,
                  p.nearestStroke->c_str());
    out += text;
  }
  return out;
}

}  // namespace

std::vector<std::string> heatMapAdvice(const HeatMapResult& heat, std::size_t foldedTriangles,
                                       const HeatAdviceBar& bar) {
  std::vector<std::string> advice;
  char text[200];
  if (foldedTriangles > 0) {
    std::snprintf(text, sizeof(text), "the map folds %zu grid triangles: add strokes where the mesh's parts meet",
                  foldedTriangles);
    advice.emplace_back(text);
  }
  const HeatMeasureSummary& distance = heat.of(HeatMeasure::Distance);
  if (distance.largest > bar.distance && !distance.worst.empty()) {
    std::snprintf(text, sizeof(text), "distance is %.4f of the diagonal at its worst, over %.4f: ", distance.largest,
                  bar.distance);
    advice.push_back(text + std::string("worst at ") + describePlace(distance.worst.front()) +
                     "; add a stroke around that part or use a finer polycube there");
  }
  const HeatMeasureSummary& angle = heat.of(HeatMeasure::Angle);
  if ((angle.mean > bar.meanAngle || angle.largest > bar.stretch) && !angle.worst.empty()) {
    std::snprintf(text, sizeof(text), "angle distortion is %.3f on average and %.3g at its worst: ", angle.mean,
                  angle.largest);
    advice.push_back(text + std::string("the map stretches most at ") + describePlace(angle.worst.front()) +
                     "; pin that part with a stroke, or give it polycube cells shaped more like it");
  }
  const HeatMeasureSummary& area = heat.of(HeatMeasure::Area);
  if (area.mean > bar.meanArea && !area.worst.empty()) {
    std::snprintf(text, sizeof(text), "area distortion is %.3f on average, over %.2f: ", area.mean, bar.meanArea);
    advice.push_back(text + std::string("the map's area changes most at ") + describePlace(area.worst.front()) +
                     "; give that part more (or fewer) polycube squares, as its size on the mesh asks");
  }
  return advice;
}

void describeWorstPlaces(HeatMapResult& heat, const PolycubeSurface& surface, const SnappedStrokes& strokes,
                         double diagonal) {
  for (HeatMeasureSummary& s : heat.summary)
    for (WorstPlace& p : s.worst) {
      p.square = surface.quadSquare[p.face];
      p.cell = surface.squareCell[p.square];
      p.axis = surface.squareAxis[p.square];
      double best = std::numeric_limits<double>::infinity();
      for (const SurfaceStroke& stroke : strokes.meshStrokes)
        for (const glm::dvec3& q : stroke.points) {
          const double d = glm::distance(p.position, q);
          if (d < best) {
            best = d;
            p.nearestStroke = stroke.name;
          }
        }
      p.strokeDistance = p.nearestStroke ? best / diagonal : 0.0;
    }
}

}  // namespace cubist
