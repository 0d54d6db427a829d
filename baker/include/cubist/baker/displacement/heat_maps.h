#pragma once
// The bake's heat maps (asset chunk HEAT; docs/design/heat-maps.md): per texel the map's angle
// and area distortion over both diagonal splits of every grid quad, and the reconstructed
// surface's distance to M in both directions; and the few worst places of each measure, for
// report.json.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "cubist/baker/displacement/displacement.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/mesh.h"
#include "cubist/engine/polycube.h"

namespace cubist {

class SurfaceQuery;

struct HeatMapOptions {
  std::size_t worstPlaces = 5;   // listed per measure
  double placeSeparation = 0.05; // of M's diagonal: a candidate this near a listed place is that place
  // The stored values' grids (powers of two): the angle distortion, log2 of the area ratio,
  // the distance as a share of M's diagonal.
  double angleStep = 1.0 / 64.0;
  double areaStep = 1.0 / 32.0;
  double distanceStep = 1.0 / 16384.0;
};

// One of the worst places of a measure: where it is on M and on the base mesh, and what of the
// inputs lies nearest (the polycube cell its base face came from, the nearest stroke on M).
struct WorstPlace {
  HeatMeasure measure = HeatMeasure::Distance;
  // angle: (s1/s2 + s2/s1) / 2 (kHeatFoldedAngle where folded); area: (r + 1/r) / 2, the
  // paper's measure of the area ratio r; distance: a share of M's diagonal.
  double value = 0.0;
  double areaRatio = 1.0;  // area: r (below 1 shrunk, above 1 stretched)
  // distance: true where M leaves the surface (a sample of M far from it), false where the
  // surface leaves M.
  bool meshToSurface = false;
  glm::dvec3 position{0.0};  // on M
  uint32_t face = 0;         // the base face, and (u, v) on it
  glm::dvec2 uv{0.5};
  // By describeWorstPlaces:
  uint32_t square = 0;
  glm::ivec3 cell{0};
  int axis = 0;  // of the square's outward normal: 0..5 = +x, -x, +y, -y, +z, -z
  std::optional<std::string> nearestStroke;  // none without strokes
  double strokeDistance = 0.0;                // from `position` to it, a share of M's diagonal
};

// Grid quads per range of a measure (both diagonals): counts[k] of values in [edges[k],
// edges[k + 1]), the last bin open above. Angle: by distortion; area: by the ratio r.
struct HeatHistogram {
  std::vector<double> edges;
  std::vector<std::size_t> counts;
};

struct HeatMeasureSummary {
  double largest = 0.0;  // angle, distance: the largest value; area: the largest (r + 1/r) / 2
  double mean = 0.0;     // over the grid quads (angle, area: (r + 1/r) / 2) or the texels (distance)
  std::vector<WorstPlace> worst;  // worst first, at least placeSeparation apart
  HeatHistogram histogram;        // angle and area only
};

struct HeatMapResult {
  // Level 0 at the dense surface's resolution, 1 channel, shared texels identical, before the
  // pooling to each face's tile size: angle, log2 area ratio, distance (HeatMeasure order).
  std::array<FaceTiles, kHeatMeasures> texels;
  std::array<HeatMeasureSummary, kHeatMeasures> summary;
  const HeatMeasureSummary& of(HeatMeasure m) const { return summary[static_cast<std::size_t>(m)]; }
};

// The reconstructed surface as the heat maps read it (export/dense_export.h makes it): its
// welded quads, and per face the (r + 1)^2 points (row j, point i) as its vertices.
struct HeatDenseSurface {
  const QuadMesh& mesh;
  const std::vector<uint32_t>& texelVertex;
  uint32_t resolution;  // r
};

// base: S_0; grid/map: S_n and phi on it (the grid's base faces are base's quads); mesh and
// meshQuery: M; dense: the asset's displaced surface at the resolution of the texels.
// A texel's distance is the largest of its point's distance to M and of the samples that lie
// nearest it: M's vertices and triangle centroids measured to the dense surface, and the dense
// quads' centres and edge midpoints measured to M (the samples of displacement.hausdorff, so
// the largest texel is that distance). A texel's distortion is the worst of the grid quads
// that touch it.
HeatMapResult measureHeatMaps(const QuadMesh& base, const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                              const GridSurface& grid, const MapSamples& map, const HeatDenseSurface& dense,
                              const HeatMapOptions& options);

// The asset's chunk: each measure pooled to every face's tile size (each texel the worst of
// the fine texels within its footprint: the largest angle and distance, the log2 area
// farthest from 0), clamped to the measure's range (kHeatRangeLow / High), mip chains as the
// displacement's (buildTileChains) and quantised on the options' grids.
AssetHeatMaps encodeHeatMaps(const QuadMesh& base, const HeatMapResult& heat, const std::vector<uint32_t>& sizes,
                             const HeatMapOptions& options);

// What to try where a number is poor, one sentence each, from the measures and the map's
// folds, against the bar of the zero-input bakes (flip-free, mean angle distortion <= 1.15,
// mean area distortion <= 1.25, distance <= 0.006 of the diagonal): where the distance is
// worst and what lies nearest, where the map stretches most. Empty when all is within it.
struct HeatAdviceBar {
  double meanAngle = 1.15, meanArea = 1.25, distance = 0.006;
  double stretch = 1.5;  // a place this far from conformal is named even when the mean is fine
};
std::vector<std::string> heatMapAdvice(const HeatMapResult& heat, std::size_t foldedTriangles,
                                       const HeatAdviceBar& bar = {});

// Fills each worst place's polycube square and cell (surface: the polycube surface whose
// quads are the base faces) and the nearest stroke on M (the snapped strokes' points).
void describeWorstPlaces(HeatMapResult& heat, const PolycubeSurface& surface, const SnappedStrokes& strokes,
                         double diagonal);

}  // namespace cubist
