#pragma once
// Closed meshes of known genus made by the tests, with polycubes to match.
#include <string>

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

// strokes.json text with the two control points and no strokes.
std::string controlPointsJson(const glm::dvec3& meshFirst, const glm::dvec3& polycubeFirst,
                              const glm::dvec3& meshSecond, const glm::dvec3& polycubeSecond);

// Writes `mesh` as OFF.
void writeOff(const std::string& path, const TriangleMesh& mesh);

}  // namespace cubist::test
