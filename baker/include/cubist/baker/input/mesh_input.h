#pragma once
// Loading and validating the input mesh M (docs/design/pipeline.md, baker step 1).
//
// The file is read as a raw polygon soup (so that nothing the reader dislikes is dropped
// silently), then cleaned and checked in a fixed order. Repairs that cannot change the
// shape (triangulating polygons, dropping degenerate faces and unused vertices, making
// orientation consistent) are done and counted; anything that needs a decision by the
// user throws InputError with a one-line message naming the file, what is wrong, where,
// and the option or repair that helps.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "cubist/baker/input/mesh_repair.h"
#include "cubist/engine/mesh.h"

namespace cubist {

struct MeshLoadOptions {
  bool fillHoles = false;         // close open boundaries (Liepa 2003) instead of refusing them
  bool largestComponent = false;  // keep the component with most faces instead of refusing
  bool repair = false;            // fix degenerate and duplicate faces, non-manifold edges and
                                  // vertices, tiny components (mesh_repair.h) instead of refusing
  MeshRepairOptions repairOptions{};
};

// What the loader found and changed, in the order of the checks.
struct MeshLoadReport {
  std::size_t inputVertices = 0, inputFaces = 0;
  std::size_t polygonsTriangulated = 0, degenerateFacesDropped = 0, unreferencedVerticesDropped = 0;
  std::size_t componentsDropped = 0, holesFilled = 0, holeTrianglesAdded = 0, holesInflated = 0;
  bool repaired = false;      // MeshLoadOptions::repair was set
  MeshRepairReport repair;    // what it changed
  int genus = 0;
};

struct LoadedMesh {
  TriangleMesh mesh;  // closed, edge- and vertex-manifold, one component, CCW from outside
  MeshLoadReport report;
};

// Reads OBJ, PLY, OFF or STL (ASCII or binary) and returns a mesh that satisfies the
// contract above, or throws InputError. Vertices keep their input order (minus dropped
// ones); vertices and triangles added by hole filling come last.
LoadedMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options = {});

// Per-vertex weights painted over a mesh (a morph target's per-texel weights, asset.h): the
// file's triangles as they are (polygons triangulated, degenerate faces dropped; no other
// checks, it is only looked up) and each vertex's colour as a weight, the mean of red, green
// and blue in [0, 1] (white 1, black 0). Reads PLY, OFF or OBJ with vertex colours; throws
// InputError naming the file for one without them (naming the first uncoloured vertex).
struct PaintedSurface {
  TriangleMesh mesh;
  std::vector<float> weights;  // per vertex of mesh
};
PaintedSurface loadPaintedSurface(const std::filesystem::path& path);

}  // namespace cubist
