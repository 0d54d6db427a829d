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
MapMetrics distortionMetrics(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map);
void measureHausdorff(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                      const GridSurface& grid, const MapSamples& map, MapMetrics& metrics);

}  // namespace cubist
