#pragma once
// A hand-made polycube P fitted onto its mesh M, for the default correspondences of a bake
// with no strokes (beyond the paper). A hand-made polycube is coarse against M's shape (a limb
// is a short run of cubes), so P's lattice vertices paired with M's nearest points bunch on the
// side of M nearest the cubes and leave the rest of M to few samples. Fitted first, P's surface
// lies on M, and its lattice vertices spread over M as an automatic polycube's do.
//
// The fit: a similarity (scale and translation from the surfaces' area centroids and areas, the
// rotation among the 24 axis permutations whose closest-point distance is lowest, the identity
// kept unless another is clearly better), refined by closest points both ways (Umeyama); then a
// non-rigid fit of P's refined surface onto M (closest points both ways against the Laplacian
// of the displacement, the stiffness lowered step by step, as in Amberg et al.'s non-rigid ICP).
#include <cstddef>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

struct PolycubeFitOptions {
  int rigidIterations = 20;  // closest-point refinements of the similarity
  // Another of the 24 axis rotations replaces the identity only when its mean distance is
  // below this fraction of the identity's: a hand-made polycube is almost always built in its
  // mesh's frame, and a symmetric shape scores its mirror images nearly alike.
  double rotationPreference = 0.7;
  int refinement = 4;  // each of P's triangles split n x n for the non-rigid fit
  // Stiffness of the Laplacian of the displacement against the closest-point terms, lowered
  // geometrically from the first to the last over the steps.
  int nonRigidSteps = 8;
  double stiffnessFirst = 20.0, stiffnessLast = 0.5;
  int iterationsPerStep = 2;
};

struct PolycubeFit {
  // The similarity: x -> scale * rotation * x + translation.
  glm::dmat3 rotation{1.0};
  double scale = 1.0;
  glm::dvec3 translation{0.0};
  // P's surface refined (its own vertices first, in their order), and the same fitted onto M.
  TriangleMesh refined, fitted;
  double meanDistanceRigid = 0.0, meanDistance = 0.0;  // of the fitted vertices to M, after each part
};

// `polycubeTriangles`: P's surface as triangles; `mesh`: M. Both closed and non-empty.
PolycubeFit fitPolycubeToMesh(const TriangleMesh& polycubeTriangles, const TriangleMesh& mesh,
                              const PolycubeFitOptions& options = {});

}  // namespace cubist
