#pragma once
// Carrying phi from a coarser S_k to a finer one.
#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/map/patch_maps.h"
#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

// phi on a finer grid (same polycube, more levels) from phi on a coarser one.
MapSamples prolongateMap(const TriangleMesh& mesh, const GridSurface& coarse, const MapSamples& coarseMap,
                         const GridSurface& fine);
// The same through the patch maps: each coarse vertex's image carried back to P (the patch
// maps' inverse), those points interpolated over each coarse quad on P, and carried to M by the
// patch maps. `polycubeQuery` is over the segmentation's polycube surface.
MapSamples prolongateThroughPatches(const PatchParameterization& patches, const SurfaceQuery& polycubeQuery,
                                    const TriangleMesh& mesh, const GridSurface& coarse, const MapSamples& coarseMap,
                                    const GridSurface& fine);

}  // namespace cubist
