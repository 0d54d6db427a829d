#pragma once
// Folds laid out again in a chart of M around them (beyond the paper).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/repair/untangle.h"
#include "cubist/engine/mesh.h"

namespace cubist {

// Beyond the paper: each fold the metrics' test still counts after the untangling (and the
// untangling on M, below) is laid out again in a chart of M around it. M's triangles within a
// few rings of those under the fold (as many as still make a disc) get the patch maps'
// harmonic map to the unit disc; the grid vertices connected to the fold within a circle of
// that chart around it (captured ones excepted) get Tutte's embedding there, their other
// neighbours held, and are carried back onto M through the chart; the untangling then takes
// what crosses a sharp crease against M's normals. Kept, at the first circle that works, if
// fewer grid triangles are flipped by the metrics' test and no more are turned over on M
// (unfoldedFlips). A chart, for a fold the untangling leaves can sit at a saddle of M (angles
// summing well over 360 degrees), where the grid is folded on M in a whole ring of triangles
// around it, most of which the metrics' test passes.
struct ChartRepairOptions {
  std::vector<double> radii = {0.1, 0.2, 0.35, 0.5, 0.7};  // of the way from the fold to the chart's edge
  int chartRings = 3;                // rings of M's triangles around the fold's, at most once a disc
  int maxChartRings = 12;            // the most rings searched for a first disc
  int sweeps = 3000;                 // Gauss-Seidel sweeps toward Tutte's embedding
  // Each layout carried back costs an untangling and two counts over S_n: more folds than
  // maxFolds are left as the untangling left them, and no more than maxTrials layouts are
  // carried back in all.
  std::size_t maxFolds = 50;
  std::size_t maxTrials = 20;
};
struct ChartRepairResult {
  std::size_t before = 0, after = 0;  // flipped by the metrics' test
  std::size_t repaired = 0;           // folds whose chart was kept
  std::size_t trials = 0;             // layouts carried back onto M
};
ChartRepairResult repairFoldsInCharts(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                      const ChartRepairOptions& options = {}, const UntangleOptions& untangling = {},
                                      const std::vector<uint8_t>& held = {});

}  // namespace cubist
