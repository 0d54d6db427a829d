#pragma once
// The untangling judged on M itself as well as against its normals (beyond the paper).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/repair/chart_repair.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/engine/mesh.h"

namespace cubist {

// After the untangling (beyond the paper): the triangles turned over on M (unfoldedFlips),
// most of which the metrics' test passes, opened by the untangling's vertex moves judged by
// both tests; the folds that leaves for the metrics' test (a triangle opened on M can face
// away from M's normals across a crease) untangled again; kept if fewer triangles are flipped
// by either test than before and no more by the metrics' test. Where that raises the
// metrics' count, its folds are first laid out again in charts of M (repairFoldsInCharts,
// given `charts`), which can bring that count back down.
struct SurfaceUntangleResult {
  std::size_t before = 0, after = 0;  // flipped by either test
  bool kept = false;
  std::size_t chartRepaired = 0;      // folds laid out again in charts on the way (if kept)
};
SurfaceUntangleResult untangleOnSurface(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                        const UntangleOptions& options = {}, const std::vector<uint8_t>& held = {},
                                        const ChartRepairOptions* charts = nullptr);

}  // namespace cubist
