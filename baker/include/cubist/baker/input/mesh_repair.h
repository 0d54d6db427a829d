#pragma once
// `--repair`: the defects real meshes have, fixed on the loader's triangle soup before its
// checks run (docs/design/mesh-repair.md). Each step changes the connectivity only, never a
// position (a collapsed needle keeps one of its corners), and counts what it changed:
//  1. degenerate triangles (area at most the loader's threshold): a needle, whose shortest
//     edge is tiny, has that edge collapsed; a cap, whose third corner lies on its longest
//     edge, has that edge flipped with the neighbouring triangle; so no hole is left where
//     the loader alone would drop the face;
//  2. duplicate triangles (the same three corners): copies in opposite orientation cancel
//     (a fin folded onto itself, which makes a self-touching fan at its tip), and one copy
//     of the rest is kept only where the mesh around needs it to stay closed;
//  3. non-manifold edges (more than two triangles): the triangles around the edge, sorted by
//     angle about it, are paired so that each pair bounds one wedge of the solid, and a
//     triangle left without a partner (a fin or an inner wall) is removed; then
//  4. non-manifold vertices (several fans of triangles, the surface touching itself at a
//     point, including the ends of the split edges): every fan beyond the first gets its own
//     copy of the vertex;
//  5. tiny components: pieces with fewer triangles than a small fraction of the largest.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

#include "cubist/baker/input/mesh_checks.h"

namespace cubist {

struct MeshRepairOptions {
  // A triangle is degenerate when its area is at most this fraction of the squared
  // bounding-box diagonal (the loader's own threshold for dropping faces).
  double degenerateRelativeArea = 1e-14;
  // A degenerate triangle whose shortest edge is at most this fraction of the diagonal is a
  // needle (its edge is collapsed, moving the surface by at most that much); any other is a
  // cap (its longest edge is flipped).
  double collapseRelativeLength = 1e-6;
  // Rounds of collapses and flips (a flip can leave a new degenerate triangle beside a
  // collinear neighbour); what is still degenerate after them is dropped by the loader.
  int maxDegeneratePasses = 8;
  // Components with fewer triangles than this fraction of the largest component's are
  // removed (0 keeps every component).
  double tinyComponentFraction = 0.01;
};

// What the repair changed; every count is zero on a mesh that needed nothing.
struct MeshRepairReport {
  std::size_t needlesCollapsed = 0;            // short edges of degenerate triangles collapsed (each takes the
                                               // needle and the triangle across that edge with it)
  std::size_t capsFlipped = 0;                 // long edges of degenerate triangles flipped
  std::size_t duplicateFacesRemoved = 0;       // triangles removed as copies of another
  std::size_t nonManifoldEdges = 0;            // edges that had more than two triangles (paired, split)
  std::size_t unpairedFacesRemoved = 0;        // triangles on such an edge without a partner (fins, inner walls)
  std::size_t nonManifoldVertices = 0;         // vertices that had several fans of triangles (split)
  std::size_t verticesAdded = 0;               // copies made for those fans (appended after the others)
  std::size_t tinyComponentsRemoved = 0;       // pieces removed as tiny
  std::size_t tinyComponentTrianglesRemoved = 0;
  std::size_t changes() const;  // the sum of the counts above but the vertices added and triangles removed
};

// "4 duplicate faces removed, 2 non-manifold edges split, ..." (the non-zero counts), or
// "nothing changed" when every count is zero.
std::string describeRepair(const MeshRepairReport& report);

// Serialised into report.json's mesh record as "repair" (snake_case names of the fields).
void to_json(nlohmann::json& j, const MeshRepairReport& report);

// Steps 1-2, on triangles with corners as read (before the loader drops degenerate faces).
void repairDegenerateAndDuplicateFaces(const std::vector<glm::dvec3>& positions,
                                       std::vector<mesh_checks::Triangle>& triangles,
                                       const MeshRepairOptions& options, MeshRepairReport& report);

// Steps 3-5, on triangles without degenerate faces and unused vertices. New vertex copies
// are appended to `positions` and `inputIndex` (which keeps naming the file's vertex).
// Afterwards every edge has at most two triangles and every vertex one fan.
void repairNonManifold(std::vector<glm::dvec3>& positions, std::vector<mesh_checks::Triangle>& triangles,
                       std::vector<uint32_t>& inputIndex, const MeshRepairOptions& options,
                       MeshRepairReport& report);

}  // namespace cubist
