#pragma once
// The polycube P (docs/design/pipeline.md, "polycube.json"): a set of unit lattice cells, and
// its surface, the cell faces between a filled and an empty cell, as a welded quad mesh.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

inline constexpr int kPolycubeFormatVersion = 1;
inline constexpr int kPolycubeMaxBaseSplit = 16;
// Cell coordinates are kept well inside int range so that lattice coordinates scaled by
// base_split (at most 16) stay exact.
inline constexpr int kPolycubeMaxCellCoordinate = 1 << 20;

struct Polycube {
  double cellSize = 1.0;
  glm::dvec3 origin{0.0};
  // Optional "rotation" (rows of a proper rotation matrix): cell [i,j,k] spans
  // origin + rotation * (cell_size * [i,j,k] .. [i+1,j+1,k+1]). Identity when absent, as in
  // docs/design/pipeline.md's axis-aligned polycubes; an automatic polycube aligned to the
  // mesh's principal axes (--align pca) carries one.
  glm::dmat3 rotation{1.0};
  std::vector<glm::ivec3> cells;  // in file order, no duplicates
  int baseSplit = 1;              // each surface square becomes baseSplit x baseSplit quads
  // Optional "unsimplified" (an automatic polycube's simplification undone): the cells to add
  // to and to remove from `cells` for the polycube the map is made on and carried from.
  std::vector<glm::ivec3> unsimplifiedAdd, unsimplifiedRemove;
  // Optional "automatic": true on a polycube cubist-bake made from the mesh (a voxelisation,
  // within a cell of M) rather than one an artist built; the map's defaults follow from it.
  bool automatic = false;
};

// Parse and validate polycube.json. Throws InputError (one line naming the file and the
// field or cell) for bad JSON, an unknown format or version, missing or ill-typed fields,
// cell_size <= 0, no cells, duplicate cells, or base_split outside 1..16.
// Does not check the surface; buildPolycubeSurface does.
Polycube readPolycube(const std::filesystem::path& path);
Polycube parsePolycube(std::string_view json, const std::string& sourceName);

// Whether the polycube names an unsimplified one, and that polycube (its cells in z, y, x order).
bool hasUnsimplified(const Polycube& polycube);
Polycube unsimplifiedPolycube(const Polycube& polycube);

// Outward normal direction of a surface square: 0..5 = +x, -x, +y, -y, +z, -z.
enum class SquareAxis : uint8_t { PosX = 0, NegX, PosY, NegY, PosZ, NegZ };

struct PolycubeSurface {
  QuadMesh mesh;                      // welded, CCW quads seen from outside (outward normals)
  std::vector<uint32_t> quadSquare;   // per quad: index of the exposed cell face ("square")
  std::vector<uint8_t> squareAxis;    // per square: 0..5 = +x,-x,+y,-y,+z,-z outward normal
  std::vector<glm::ivec3> squareCell; // per square: the filled cell it belongs to
  int genus = 0;
};

// Builds P's surface and checks that it is one closed 2-manifold: throws InputError naming
// the two cells for cells that touch only along an edge or only at a corner, naming a cell
// of a second piece when the cells are not face-connected, and naming a cell next to an
// enclosed empty cavity (which would make a second surface component).
PolycubeSurface buildPolycubeSurface(const Polycube& polycube, const std::string& sourceName);

// Two CCW triangles per quad: (a,b,c) and (a,c,d).
TriangleMesh triangulate(const QuadMesh& quads);

}  // namespace cubist
