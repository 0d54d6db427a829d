#pragma once
// Relaxation of phi toward an isometry or a conformal map (beyond the paper).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/mesh.h"

namespace cubist {

class SurfaceQuery;

// Beyond the paper: phi relaxed toward an isometry of P onto M (as-rigid-as-possible energy),
// or toward a conformal map, or a blend of the two (conformalBlend), by damped Gauss-Newton
// steps in M's tangent planes, each solved for the whole grid at once and projected back onto
// M; `pinned` grid vertices are held by springs where they are.
// Steps that raise the energy are refused (see map_relaxation.cpp).
struct RelaxationOptions {
  // The pipeline relaxes on the finest S_k with at most coarseVertexBudget grid vertices
  // (about squares x 4^k; k >= 1), then on finerLevels more, and carries phi on to S_n, where
  // the paper's smoothing cleans up after the carrying. A budget rather than a fixed level,
  // for a Gauss-Newton step's cost grows with the grid: on a polycube of many squares a coarser
  // level and a finer one after it cost far less than the finer level alone and reach lower
  // distortion and distance, while a polycube of few squares can start finer.
  int coarseVertexBudget = 16000;
  int finerLevels = 1;
  int maxIterations = 40;   // on the coarse level
  int fineIterations = 5;   // on each finer level
  int fineCgIterations = 300;  // cgIterations there
  // How phi reaches the relaxation's finer levels: by closest points to the coarse cells'
  // bilinear blends (prolongateMap), or through the patch maps (prolongateThroughPatches),
  // which keeps their coverage of M's thin parts but brings back folds where they are
  // distorted, for the finer level's relaxation to undo: see withBarrier().
  double initialDamping = 1e-3;  // times the diagonal: pulls each vertex toward where it was
  double maxDamping = 1e4;
  double pinStiffness = 0.1;     // of each stroke sample's spring, relative to a grid vertex's
  double tolerance = 1e-4;       // stop when an iteration lowers the energy by less than this share
  // How far the target gives up area for angles: 0 an isometry (ARAP); 1 the similarity nearest
  // to each triangle's Jacobian (as-similar-as-possible: a conformal map, any scale); between,
  // that similarity's scale blended toward the isometry's. Raising it lowers angle distortion
  // and raises area distortion; at 1 nothing holds the scale and the grid slides over M.
  double conformalBlend = 0.0;
  // Coverage springs: every mesh vertex farther than coverageThreshold mean grid edges from
  // phi's image pulls the closest point of that image toward it (stiffness relative to a grid
  // vertex's), found again each iteration, so the relaxation cannot leave a thin part
  // uncovered. 0 turns them off.
  double coverageStiffness = 10.0;
  double coverageThreshold = 0.5;
  // Injective: every grid triangle that faces along M at an iteration's start (and whose
  // smaller singular value, isometry 1, is at least barrierMinSingular) is held to a barrier
  // energy instead of the target above: the symmetric Dirichlet energy (|J|^2 + |J^-1|^2)
  // blended by conformalBlend with the angle distortion, both infinite as the triangle
  // degenerates, minimised through SLIM's reweighted proxy; a step is halved until none of them
  // folds. Folded triangles keep the target above until they unfold. With the barrier a high
  // conformalBlend reaches nearly the angles of a conformal target without the grid sliding.
  // The threshold is low, for the triangles it leaves out have only the target above to hold
  // them, and a higher one lets the relaxation crush and fold some of them.
  bool injective = false;
  double barrierMinSingular = 0.02;
  bool carryThroughPatches = false;
  // Each Gauss-Newton step is solved by conjugate gradients from zero. A sparse Cholesky
  // factorisation gives the same maps at several times the cost (one factorisation per
  // refused step too); on the finer levels phi is already right at large scales, so the step
  // is mostly local.
  int cgIterations = 300;
  double cgTolerance = 1e-4;
};
// `options` with the barrier, the way cubist-bake --relax-injective relaxes: phi carried onto
// the finer level through the patch maps and relaxed there for 20 iterations, each step's
// solve cut at 50 conjugate-gradient iterations. Carried by closest points, phi loses some of
// its coverage of thin parts and keeps folds that the finer levels do not undo; through the
// patch maps it keeps that coverage and brings back many more folds, but ones the barrier's
// iterations undo. (Other cuts and iteration counts leave a few folds as well, varying
// without a trend: the folds left are few, not stable.)
RelaxationOptions withBarrier(RelaxationOptions options);
struct RelaxationResult {
  int iterations = 0;
  std::size_t pinned = 0, flipsBefore = 0, flipsAfter = 0;
  double energyBefore = 0.0, energyAfter = 0.0;
};
RelaxationResult relaxMap(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const GridSurface& grid,
                          MapSamples& map, const std::vector<uint32_t>& pinned, const RelaxationOptions& options = {});

}  // namespace cubist
