#pragma once
// PLY files that store their surface as triangle strips (`element tristrips` with a list
// property `vertex_indices`, -1 restarting a strip), as the Stanford scans do. OpenMesh's
// PLY reader knows only `element face` and reads such a file as a point cloud, so the mesh
// loader reads these files itself (ASCII and both binary byte orders), and any `face`
// element beside the strips too.
#include <filesystem>
#include <vector>

#include "cubist/baker/input/mesh_checks.h"

namespace cubist {

// Whether the PLY file's header declares an element named `tristrips` (false for a file
// that is not PLY or has no readable header: the ordinary reader then reports it).
bool plyHasTriangleStrips(const std::filesystem::path& path);

struct PlyStripOptions {
  // Triangles with a repeated corner join strips in many files (a strip turns or jumps by
  // repeating an index); they are no surface and are not counted as faces. Off: every
  // strip triangle becomes a face, and the loader drops the degenerate ones and counts them.
  bool skipJoiningTriangles = true;
};

// Reads positions, `face` polygons and decoded strips into a polygon soup: within a strip
// v0 v1 v2 v3 ..., triangle i is (v_i, v_i+1, v_i+2) for even i and (v_i+1, v_i, v_i+2) for
// odd i, so every triangle has the first one's orientation; -1 ends a strip. With `greys`,
// each vertex's `red`/`green`/`blue` mean in [0, 1] (NaN without them). Throws InputError
// naming the file for a damaged or truncated file, an unsupported property type, or an
// index outside the vertex list (naming the strip or face).
mesh_checks::PolygonSoup readPlyWithStrips(const std::filesystem::path& path, std::vector<float>* greys = nullptr,
                                           const PlyStripOptions& options = {});

}  // namespace cubist
