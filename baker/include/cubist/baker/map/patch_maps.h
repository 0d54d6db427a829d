#pragma once
// The patch maps phi_0 = (disc map of M's patch)^-1 o (disc map of P's patch) (paper 3.2.4).
#include <cstddef>
#include <memory>
#include <vector>

#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/map/disc_map.h"
#include "cubist/baker/map/grid_surface.h"
#include "cubist/baker/segmentation/segmentation.h"

namespace cubist {

// Maps every patch pair to the unit disc (mean-value harmonic maps with the pair's samples at
// the same angles) and carries each grid vertex P -> disc -> M. `polycubeQuery` is built over
// segmentation.polycube's surface.
struct PatchMapStats {
  std::size_t patches = 0, flippedMeshTriangles = 0, flippedPolycubeTriangles = 0;
};
// The patch pairs' disc maps, kept so that points can be carried both ways: P -> disc -> M
// (phi_0, the patch maps) and M -> disc -> P (its inverse). Keeps a reference to `segmentation`.
class PatchParameterization {
public:
  explicit PatchParameterization(const Segmentation& segmentation, const DiscMapOptions& discs = {});
  ~PatchParameterization();
  PatchParameterization(const PatchParameterization&) = delete;
  PatchParameterization& operator=(const PatchParameterization&) = delete;

  const PatchMapStats& stats() const;
  // A point of segmentation.polycube's triangle at `barycentric` -> its image on M, and back.
  SurfacePoint toMesh(uint32_t polycubeTriangle, const glm::dvec3& barycentric) const;
  SurfacePoint toPolycube(uint32_t meshTriangle, const glm::dvec3& barycentric) const;

private:
  struct Data;
  std::unique_ptr<Data> data_;
};
// phi at the closest point of P to each of `points`; `polycubeQuery` is over the segmentation's
// polycube surface.
MapSamples carryToMesh(const PatchParameterization& patches, const SurfaceQuery& polycubeQuery,
                       const std::vector<glm::dvec3>& points);
MapSamples composePatchMaps(const PatchParameterization& patches, const SurfaceQuery& polycubeQuery,
                            const GridSurface& grid);

}  // namespace cubist
