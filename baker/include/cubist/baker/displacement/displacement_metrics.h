#pragma once
// How far the ACC patches are from the exact Catmull-Clark limit they approximate.
#include <cstddef>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/mesh.h"

namespace cubist {

// ACC patches of the asset's base mesh against its exact Catmull-Clark limit (OpenSubdiv,
// adaptive with Gregory end caps) at samples x samples points per face; relative to the base
// limit surface's bounding-box diagonal.
struct AccLimitDistance {
  double max = 0.0;
  double rms = 0.0;
  std::size_t samples = 0;
};
AccLimitDistance measureAccToLimit(const QuadMesh& base, const AccPatches& patches, int samplesPerSide = 9);

}  // namespace cubist
