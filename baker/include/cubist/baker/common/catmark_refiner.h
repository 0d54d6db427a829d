#pragma once
// A closed all-quad mesh as an OpenSubdiv Catmull-Clark topology refiner, not yet refined:
// the base fit and the ACC-to-limit measurement both start from it.
#include <memory>
#include <vector>

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "cubist/engine/error.h"
#include "cubist/engine/mesh.h"

namespace cubist::detail {

inline std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> catmarkRefiner(const QuadMesh& mesh) {
  namespace Far = OpenSubdiv::Far;
  namespace Sdc = OpenSubdiv::Sdc;
  std::vector<int> vertsPerFace(mesh.quads.size(), 4);
  std::vector<Far::Index> indices;
  indices.reserve(4 * mesh.quads.size());
  for (const auto& quad : mesh.quads)
    for (uint32_t v : quad) indices.push_back(static_cast<Far::Index>(v));
  Far::TopologyDescriptor descriptor;
  descriptor.numVertices = static_cast<int>(mesh.positions.size());
  descriptor.numFaces = static_cast<int>(mesh.quads.size());
  descriptor.numVertsPerFace = vertsPerFace.data();
  descriptor.vertIndicesPerFace = indices.data();
  // S_0 is closed, so the boundary rule never applies; it is set only because one is required.
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(descriptor, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  CUBIST_ASSERT(refiner != nullptr, "OpenSubdiv accepts a checked closed quad mesh");
  return refiner;
}

}  // namespace cubist::detail
