#pragma once
// The paper's quality measures of phi on S_n (section 5), and the flip test they count by.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

// Indices of the flipped grid triangles (two per quad: (q0, q1, q2), (q0, q2, q3)), by the
// test the metrics count.
std::vector<uint32_t> flippedGridTriangles(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map);
// The same test and the angle distortion for one grid triangle, for local repairs; `scale`
// makes the total areas of S_n and its image match (gridAreaScale).
double gridAreaScale(const GridSurface& grid, const MapSamples& map);
struct GridTriangleQuality {
  bool flipped = false;
  double angleDistortion = 0.0;  // 0 when flipped
};
GridTriangleQuality gridTriangleQuality(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                        uint32_t triangle, double scale);

// Paper's metrics on S_n -> M, each 1 for an isometry (after scaling to equal total area).
struct MapMetrics {
  double angleDistortion = 0.0;  // area-weighted mean of (s1/s2 + s2/s1) / 2
  double areaDistortion = 0.0;   // area-weighted mean of (s1 s2 + 1/(s1 s2)) / 2
  std::size_t flippedElements = 0, elements = 0;
  double hausdorff = 0.0;        // max of both one-sided distances, relative to M's bbox diagonal
  double meshToGrid = 0.0, gridToMesh = 0.0;
  std::size_t unfoldedFlipped = 0, unfoldedMeasured = 0;  // unfoldedFlips(), set by the pipeline
};
// Per grid quad, the same measures over both of its diagonal splits (a bilinear quad prefers
// neither): (q0, q1, q2), (q0, q2, q3) and (q0, q1, q3), (q1, q2, q3), the mean of the four
// triangles' values (they have equal areas on P). A folded triangle's angle distortion counts
// as `foldedAngle`, and it has no area ratio: the area is the mean over the others (0 if none).
struct GridQuadDistortion {
  float angle = 1.0f;    // mean (s1/s2 + s2/s1) / 2
  float logArea = 0.0f;  // mean log2 of s1 s2, after the scale that makes the total areas equal
  uint8_t folded = 0;    // of the four triangles
};
std::vector<GridQuadDistortion> gridQuadDistortion(const TriangleMesh& mesh, const GridSurface& grid,
                                                   const MapSamples& map, float foldedAngle);

MapMetrics distortionMetrics(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map);
void measureHausdorff(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                      const GridSurface& grid, const MapSamples& map, MapMetrics& metrics);

}  // namespace cubist
