#pragma once
// The reference a game would ship instead of a Cubist asset, as cubist-mesh-reference
// --write-levels leaves it (baker/app/mesh_reference.cpp): the input mesh M and its
// meshoptimizer levels as binary PLY, listed in levels.json with each level's Hausdorff
// distance to M. Read here without the baker (the runtime never links it), for
// cubist-view --bench-scene. No Vulkan here.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "cubist/runtime/view.h"

namespace cubist::runtime {

struct IndexedMesh {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;  // three per triangle, counter-clockwise from outside
};

// Reads exactly the layout cubist-mesh-reference writes, and nothing else:
//   ply / format binary_little_endian 1.0 / element vertex N / property float x, y, z /
//   element face M / property list uchar uint vertex_indices / end_header
// (comment lines allowed anywhere before end_header), then N x 3 floats and M faces of
// count 3 and three indices below N, to the last byte. Anything else (another format or
// property, a polygon, an index out of range, a non-finite position, a short or long file)
// throws InputError naming the file and what is wrong.
IndexedMesh readBinaryPly(const std::filesystem::path& path);

// An input mesh for pictures (cubist-report): ASCII OFF, or OBJ (its `v` and `f` lines;
// polygons as fans, negative indices and v/vt/vn forms allowed), or the PLY above. Throws
// InputError naming the file (and the line) for anything else or out of range.
IndexedMesh readTriangleMesh(const std::filesystem::path& path);

// Per-vertex normals: the sum of the unnormalised normals (twice the area) of the triangles
// around each vertex, normalised; so large triangles weigh more and slivers do not tip a
// vertex. A vertex of no triangle, or whose triangles cancel, gets +Y.
std::vector<glm::vec3> vertexNormals(const IndexedMesh& mesh);

// `mesh` drawn headless as --bench-scene draws the input (area-weighted vertex normals, the
// base pass's shading), framed and lit exactly as renderOffscreen frames `asset` with
// `options` (its camera and size), so the two pictures lie side by side (scene_bench.cpp).
RgbaImage renderMeshOffscreen(const IndexedMesh& mesh, const Asset& asset, const RenderOptions& options,
                              const GpuOptions& gpu);

struct ReferenceLevel {
  std::filesystem::path file;  // absolute, or relative to the working folder
  double ratio = 1.0;          // of the input's triangles, as asked of meshopt_simplify
  uint64_t triangles = 0;
  double hausdorff = 0.0;          // two-sided distance to the input, in the mesh's units
  double hausdorffRelative = 0.0;  // the same, of the input's bounding-box diagonal
};

struct ReferenceLevels {
  std::filesystem::path json;  // DIR/levels.json, for messages
  std::filesystem::path input;
  uint64_t inputTriangles = 0;
  std::string meshContentHash;  // as the bake records it in an asset's META inputs.mesh
  double diagonal = 0.0;
  std::vector<ReferenceLevel> levels;  // finest first, as written
};

// DIR/levels.json; throws InputError naming it when it is missing, not JSON, or lacks a
// field (named).
ReferenceLevels readReferenceLevels(const std::filesystem::path& dir);

// Pixels per world unit, vertically, of a short segment at `point` seen through
// `viewProjection` (Vulkan clip space) on a framebuffer `heightPixels` tall: the length of
// the gradient of the point's NDC y, times half the height. At the centre of the view it is
// (H / 2) / (depth tan(fovY / 2)); horizontally it is the same (the projection keeps pixels
// square).
double pixelsPerUnit(const glm::mat4& viewProjection, const glm::vec3& point, uint32_t heightPixels);

// The level a distance-based LOD picks: the one with the fewest triangles whose Hausdorff
// distance, projected at `pixelsPerUnit`, is at most `tauPixels`. When none is within it, the
// one with the smallest distance (the finest). `levels` must not be empty.
std::size_t chooseLevel(const std::vector<ReferenceLevel>& levels, double pixelsPerUnit, double tauPixels);

}  // namespace cubist::runtime
