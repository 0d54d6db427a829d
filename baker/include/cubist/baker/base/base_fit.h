#pragma once
// The base mesh S_0 by reverse subdivision (paper 4.4 step 1): the control positions of a
// closed all-quad mesh chosen so that its Catmull-Clark limit surface passes as close as
// possible (least squares) to target points given at (face, u, v) surface parameters.
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

struct BaseFitOptions {
  // Weight of the fairness term |L x|^2 (L: the uniform Laplacian of the control net),
  // relative to the data term: it is scaled by trace(A^T A) / trace(L^T L), so the result
  // does not depend on the model's size or on how many samples there are. It keeps the
  // system solvable where samples are few and damps control points that few samples see;
  // 0 turns it off (then the samples alone must determine every control point).
  double smoothness = 1e-4;
  // Adaptive refinement depth around irregular vertices; OpenSubdiv closes the rest with
  // Gregory end-cap patches, so this is how closely "limit" means the exact limit there.
  int isolationLevel = 4;
};

struct BaseFitResult {
  QuadMesh base;  // the topology's quads with the fitted positions
  // |limit(S_0) - target| at the samples, relative to the targets' bounding-box diagonal.
  double rmsResidual = 0.0, maxResidual = 0.0;
  std::size_t samples = 0;
};

// topology: S_0 as a closed all-quad mesh. Only its connectivity enters the fit (the solve
// is direct, so no initial guess is needed); its positions are replaced in the result.
// sample i lies on quad sampleFace[i] at sampleUv[i] in OpenSubdiv's quad parameterisation
// (corners 0,1,2,3 of the quad at (0,0),(1,0),(1,1),(0,1)) and should map to targets[i].
BaseFitResult fitBaseMesh(const QuadMesh& topology, const std::vector<uint32_t>& sampleFace,
                          const std::vector<glm::dvec2>& sampleUv,
                          const std::vector<glm::dvec3>& targets, const BaseFitOptions& options = {});

}  // namespace cubist
