#pragma once
// Carrying a map made on one polycube to another on the same lattice (beyond the paper). The
// automatic polycube's simplification changes a few cells, but a map made on the simplified
// polycube from scratch is a new draw (docs/benchmarks.md: zero-input bakes), so the map is
// made on the polycube as voxelised and carried over: grid vertices the two surfaces share
// keep their images, and the squares only the target has are filled harmonically from their
// border and projected onto M. The untangling then mends what the filling folded.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/mesh.h"
#include "cubist/engine/polycube.h"

namespace cubist {

struct CarriedMap {
  MapSamples map;               // on the target grid
  std::vector<uint8_t> filledVertex;  // per target grid vertex: not carried as it was
  std::vector<uint8_t> held;          // per target grid vertex: holds a held vertex's image
  std::size_t kept = 0;         // grid vertices at a point of both surfaces: the image carried
  std::size_t filled = 0;       // the others
  // Regions of the others laid onto what only `from` has through a disc, and those filled
  // harmonically (not a disc, or no such counterpart).
  std::size_t discRegions = 0, harmonicRegions = 0;
};

// `from` and `to` must share the lattice (cell size, origin, rotation, base split) and the
// grids their resolution. `fromHeld` (per from-grid vertex, or empty): vertices the untangling
// holds (captured tips), whose images stay images of held vertices, those inside a disc region
// taken by the target vertex laid out nearest to them. Throws InputError when some part of `to` shares no grid vertex with
// `from` (nothing to fill it from), naming a cell of that part.
CarriedMap carryMap(const SurfaceQuery& meshQuery, const Polycube& from,
                    const GridSurface& fromGrid, const MapSamples& fromMap, const Polycube& to,
                    const PolycubeSurface& toSurface, const GridSurface& toGrid,
                    const std::vector<uint8_t>& fromHeld = {});

}  // namespace cubist
