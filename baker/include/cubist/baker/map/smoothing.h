#pragma once
// Global smoothing of phi on S_n (paper 3.2.5).
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/mesh.h"

namespace cubist {

// Global smoothing (paper 3.2.5): explicit steps p <- p - delta (Laplacian p) tangential to M
// with the uniform grid Laplacian, each step projected back onto M.
struct SmoothingOptions {
  int maxIterations = 300;
  double step = 0.05;
  int checkEvery = 20;  // distortion is measured this often; smoothing stops when it stalls
  double minImprovement = 1e-4;
};
struct SmoothingResult {
  int iterations = 0;
  double angleBefore = 0.0, angleAfter = 0.0;
};
SmoothingResult smoothMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                          const SmoothingOptions& options = {});
// The smoothing's steps, `iterations` of them, only at the grid vertices marked `moving` and
// `rings` rings around them, except those `held` (a map carried to another polycube:
// map_carry.h); undone if the angle distortion rose.
SmoothingResult smoothMapAround(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                const std::vector<uint8_t>& moving, const std::vector<uint8_t>& held, int rings,
                                int iterations, double step);

}  // namespace cubist
