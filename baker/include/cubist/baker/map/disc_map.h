#pragma once
// Harmonic maps of disc-topology patches to the unit disc (paper 3.2.4).
//
// Weights: Floater's mean-value coordinates. They are positive for every interior vertex of
// any triangulation, so by Tutte/Floater the map of a patch onto a convex boundary polygon is
// an embedding (no flipped triangle), which cotangent weights do not guarantee on the
// obtuse, scan-quality triangles of real meshes. The price is a non-symmetric system, solved
// with a sparse LU factorisation shared by the u and v solves.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace cubist {

struct DiscBoundaryAnchor {
  std::size_t boundaryIndex;  // position in the boundary loop
  double angle;               // radians, increasing counter-clockwise along the loop
};

// Places the boundary loop on the unit circle: anchors at their angles (strictly increasing
// along the loop, within one turn of the first), the vertices between two anchors spread by
// arc length. With no anchors, the whole loop is spread by arc length from angle 0.
std::vector<glm::dvec2> circleBoundary(const std::vector<glm::dvec3>& positions,
                                       const std::vector<uint32_t>& boundaryLoop,
                                       const std::vector<DiscBoundaryAnchor>& anchors = {});

// Stretch minimisation (Yoshizawa, Belyaev and Seidel, "A fast and simple stretch-minimizing
// mesh parameterization", SMI 2004), beyond the paper: after the mean-value map, each weight
// toward vertex j is divided by the map's L2 stretch around j to a power, and the map solved
// again, as long as the patch's L2 stretch falls. The weights stay positive, so every
// iteration is still an embedding. A full power (1) lowers the Hausdorff distance but raises
// angle distortion and the flips of S_n far more; 0.25 is the default.
struct DiscMapOptions {
  int stretchIterations = 0;  // 0: the mean-value map only
  double stretchExponent = 0.25;
};

// Solves for every vertex used by `triangles` a position in the plane such that boundary
// vertices sit at `boundaryUv` and interior vertices are the mean-value-weighted average of
// their neighbours. The patch must be a topological disc whose only boundary is
// `boundaryLoop`, ordered so the patch lies to its left (counter-clockwise in the disc).
// Returns one uv per entry of `positions`; vertices outside the patch get NaN.
std::vector<glm::dvec2> harmonicDiscMap(const std::vector<glm::dvec3>& positions,
                                        const std::vector<std::array<uint32_t, 3>>& triangles,
                                        const std::vector<uint32_t>& boundaryLoop,
                                        const std::vector<glm::dvec2>& boundaryUv,
                                        const DiscMapOptions& options = {});

// Triangles whose image has non-positive signed area (flipped or degenerate).
std::size_t countFlippedTriangles(const std::vector<glm::dvec2>& uv,
                                  const std::vector<std::array<uint32_t, 3>>& triangles);

}  // namespace cubist
