#pragma once
// S_n, the polycube surface refined so that each base quad is a 2^n x 2^n grid, and phi: P -> M
// (paper 3.2.4-3.2.6) sampled at its vertices.
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"
#include "cubist/engine/polycube.h"

namespace cubist {

// S_n: the base quads of P each split into resolution x resolution grid quads, welded
// exactly on the polycube lattice. Quads keep the base quads' counter-clockwise order.
struct GridSurface {
  int resolution = 1;                 // 2^n grid quads along a base quad's side
  QuadMesh domain;                    // on P
  std::vector<uint32_t> quadBaseFace; // per grid quad: the base quad of P it lies in
  std::vector<glm::dvec2> vertexUv;   // per grid vertex: (u, v) in [0, 1]^2 of some base quad
  std::vector<uint32_t> vertexBaseFace;
};

GridSurface refinePolycubeSurface(const Polycube& polycube, const PolycubeSurface& surface, int levels);
// The integer key S_n's vertices are welded on: a point of P on the lattice refined
// baseSplit * resolution times. Two polycubes on one lattice key their shared points alike.
uint64_t gridLatticeKey(const Polycube& polycube, int resolution, const glm::dvec3& position);

// phi sampled at the grid vertices: each vertex's image on M and the M triangle it lies in.
struct MapSamples {
  std::vector<glm::dvec3> position;
  std::vector<uint32_t> meshTriangle;
};

// The grid vertex nearest to each point on P (duplicates removed).
std::vector<uint32_t> nearestGridVertices(const GridSurface& grid, const std::vector<glm::dvec3>& points);

// S_n with phi's positions, as a quad mesh on M.
QuadMesh mappedGrid(const GridSurface& grid, const MapSamples& map);

}  // namespace cubist
