// The asset's PCUB chunk from the polycube it was baked from (polycube_link.h).
#include "cubist/paint/polycube_link.h"

#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist::paint {

void attachPolycube(Asset& asset, const std::filesystem::path& polycubeJson, const std::string& assetName) {
  const Polycube polycube = readPolycube(polycubeJson);
  const PolycubeSurface surface = buildPolycubeSurface(polycube, polycubeJson.string());
  // S_0 is this surface with its vertices moved: the same quads in the same order.
  if (surface.mesh.quads != asset.base.quads || surface.quadSquare != asset.base.quadSquare)
    throw InputError(polycubeJson.string() + ": its surface (" + std::to_string(surface.mesh.quads.size()) +
                     " quads at base split " + std::to_string(polycube.baseSplit) + ") is not the base mesh of " +
                     assetName + " (" + std::to_string(asset.base.quads.size()) +
                     " quads); give the polycube the asset was baked from (for an automatic one, the polycube the bake wrote)");
  AssetPolycube& p = asset.polycube.emplace();
  for (const glm::dvec3& x : surface.mesh.positions) p.positions.emplace_back(x);
  p.squareCell = surface.squareCell;
}

}  // namespace cubist::paint
