#pragma once
// Local untangling of the folds the smoothing leaves (beyond the paper).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/mesh.h"

namespace cubist {

// Folds left after the smoothing (beyond the paper), in rounds. Each round first repairs
// vertex by vertex: a corner of a flipped grid triangle (or its neighbour) moves to the best of
// a few projected positions toward its neighbours when that leaves fewer flipped or sliver
// triangles around it, else less angle distortion; then pairs of corners and whole quads move
// together. Folds that survive (crumpled caps at claw and toe tips, where M turns within a grid
// edge) get, in the next round, stronger uniform-Laplacian steps on the flipped triangles and a
// few rings around them (projected onto M, the rest of the grid held), a ring more each round,
// before the repair runs again. The round with the fewest flips is kept (none if no round has
// fewer); few rounds, because wide regions of strong smoothing slide the grid off small features.
struct UntangleOptions {
  // A map with more folds than this is left as it is (UntangleResult::skipped): the untangling
  // repairs local tangles, a few hundred at most in a usable map, and its cost grows with them
  // (a polycube and strokes that fit M badly can leave tens of thousands, at minutes a pass).
  std::size_t maxFolds = 3000;
  int maxRounds = 4;
  int firstRings = 2;
  int stepsPerRound = 40;
  double step = 0.5;
  int vertexSweeps = 20;  // per round; 0: the Laplacian steps only
  // Then, while folds remain, rounds of the foldover-free energy (Garanzha et al. 2021) over
  // the folds and energyRings (+1 per round) rings around them; 0: none.
  int energyRounds = 3;
  int energyRings = 2;
  // A round whose region has more grid vertices than this is not run: the energy is for local
  // tangles (a usable map's regions stay well under this), and it costs up to 200 x 20
  // Gauss-Seidel sweeps of the region (a region of many thousands of vertices runs for many
  // minutes without an end).
  std::size_t energyMaxRegion = 2000;
  // All of that again from where it left off, while each pass leaves fewer folds.
  int passes = 2;
};
struct UntangleResult {
  int passes = 1;  // that lowered the folds
  int rounds = 0;  // of the kept map (in its last pass)
  int energyRounds = 0;  // of the foldover-free energy that the kept map had
  bool energySkipped = false;  // a round's region was over energyMaxRegion
  bool skipped = false;        // more folds than maxFolds: nothing done
  std::size_t flipsBefore = 0, flipsAfter = 0;
};
// `held`: per grid vertex, whether it stays where it is (empty: none).
UntangleResult untangleMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                           const UntangleOptions& options = {}, const std::vector<uint8_t>& held = {});

}  // namespace cubist
