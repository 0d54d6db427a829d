#pragma once
// Closed meshes of known genus made by the tests, with polycubes to match.
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "cubist/engine/mesh.h"
#include "cubist/engine/polycube.h"

namespace cubist::test {

// A ring torus around the y axis: major radius R in the xz plane, tube radius r.
TriangleMesh torusMesh(double majorRadius, double tubeRadius, int around, int tube);

// The polycube surface refined `levels` times, triangulated, then Taubin-smoothed so that
// its corners round off: a smooth mesh of the polycube's genus (a double torus from a
// two-hole slab), not the polycube itself.
TriangleMesh roundedPolycubeMesh(const Polycube& polycube, int levels, int smoothingSteps);

// polycube.json text for a slab of `holes` holes in a row along x (cells 2*holes+1 by 3 by
// `depth`), each hole one cell through the slab along z.
std::string slabWithHolesJson(int holes, int depth, double cellSize, const glm::dvec3& origin, int baseSplit = 1);

// polycube.json text for a slab of width x height x depth cells with a one-cell hole through
// it (along z) at each (i, j) of `holes`: genus = the number of holes. Holes must be at least
// two cells apart on x or y, or the slab's surface is not a manifold.
std::string slabWithHoleCellsJson(int width, int height, int depth, double cellSize, const std::vector<glm::ivec2>& holes,
                                  int baseSplit = 1);

// Hole layouts whose tunnels sit side by side across the x axis (the control-point axis of a
// zero-input bake of a square slab): a 2 x 2 grid in a 5 x 5 slab (genus 4), and rings of 5,
// 6, 7 or 8 holes in a 7 x 7 (5, 6) or 9 x 9 (7, 8) slab; `size` gets the slab's side.
std::vector<glm::ivec2> gridOfHoles(int& size);
std::vector<glm::ivec2> ringOfHoles(int count, int& size);
// A slab of genus 1 to 8: holes in a row (1-3), the 2 x 2 grid (4), a ring (5-8).
std::vector<glm::ivec2> holesOfGenus(int genus, int& width, int& height);

// strokes.json text with the two control points and no strokes.
std::string controlPointsJson(const glm::dvec3& meshFirst, const glm::dvec3& polycubeFirst,
                              const glm::dvec3& meshSecond, const glm::dvec3& polycubeSecond);

// Writes `mesh` as OFF.
void writeOff(const std::string& path, const TriangleMesh& mesh);

}  // namespace cubist::test
