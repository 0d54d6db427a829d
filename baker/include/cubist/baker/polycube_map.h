#pragma once
// The polycube map phi: P -> M (paper 3.2.4-3.2.6), sampled on S_n, the polycube surface
// refined so that each base quad is a 2^n x 2^n grid.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>

#include "cubist/baker/disc_map.h"
#include "cubist/baker/segmentation.h"
#include "cubist/baker/surface_query.h"
#include "cubist/engine/mesh.h"
#include "cubist/engine/polycube.h"

namespace cubist {

class SurfaceQuery;

// S_n: the base quads of P each split into resolution x resolution grid quads, welded
// exactly on the polycube lattice. Quads keep the base quads' counter-clockwise order.
struct GridSurface {
  int resolution = 1;                 // 2^n grid quads along a base quad's side
  QuadMesh domain;                    // on P
  std::vector<uint32_t> quadBaseFace; // per grid quad: the base quad of P it lies in
  std::vector<glm::dvec2> vertexUv;   // per grid vertex: (u, v) in [0, 1]^2 of some base quad
  std::vector<uint32_t> vertexBaseFace;
};

GridSurface refinePolycubeSurface(const Polycube& polycube, const PolycubeSurface& surface, int levels);
// The integer key S_n's vertices are welded on: a point of P on the lattice refined
// baseSplit * resolution times. Two polycubes on one lattice key their shared points alike.
uint64_t gridLatticeKey(const Polycube& polycube, int resolution, const glm::dvec3& position);

// phi sampled at the grid vertices: each vertex's image on M and the M triangle it lies in.
struct MapSamples {
  std::vector<glm::dvec3> position;
  std::vector<uint32_t> meshTriangle;
};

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
// `discs`: both discs of every pair with the same options (disc_map.h).
MapSamples composePatchMaps(const Segmentation& segmentation, const SurfaceQuery& polycubeQuery,
                            const GridSurface& grid, PatchMapStats* stats = nullptr,
                            const DiscMapOptions& discs = {});

// Global smoothing (paper 3.2.5): explicit steps p <- p - delta (Laplacian p) tangential to M
// with the uniform grid Laplacian, each step projected back onto M.
struct SmoothingOptions {
  int maxIterations = 300;
  double step = 0.05;
  int checkEvery = 20;  // distortion is measured this often; smoothing stops when it stalls
  double minImprovement = 1e-4;
};
struct SmoothingResult {
  int iterations = 0;
  double angleBefore = 0.0, angleAfter = 0.0;
};
SmoothingResult smoothMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                          const SmoothingOptions& options = {});
// The smoothing's steps, `iterations` of them, only at the grid vertices marked `moving` and
// `rings` rings around them, except those `held` (a map carried to another polycube:
// map_carry.h); undone if the angle distortion rose.
SmoothingResult smoothMapAround(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                const std::vector<uint8_t>& moving, const std::vector<uint8_t>& held, int rings,
                                int iterations, double step);

// Points of M that phi's image passes by (beyond the paper): tips of spikes, claws and sharp
// corners, which a few stretched grid quads span as chords. Each of M's distance samples (its
// vertices and triangle centroids, as the Hausdorff distance takes them) farther than
// `threshold` (of M's bounding-box diagonal) from the image, farthest first, takes the nearest
// corner of the image quad nearest to it (no two captured corners neighbours), and `rings`
// rings around that corner follow it by projected uniform-Laplacian steps; a capture that
// leaves more than `foldAllowance` more flipped or nearly degenerate triangles there than
// before is undone (the untangling undoes a few: a stricter test refused the knight's and the
// armadillo's largest gaps). `passes`
// times, each measuring again. The captured corners are then held by the untangling. Where
// more than `maxUncoveredShare` of the samples are far, a part of M is missing from the
// polycube (the automatic cow's legs: 17%) rather than a tip passed by, and nothing is
// captured (there the captures left 38 folds against none).
struct CaptureOptions {
  double threshold = 0.003;
  int passes = 3;
  int rings = 4;
  int steps = 40;
  double step = 0.5;
  double maxAngleDistortion = 1000.0;  // a triangle more distorted than this counts as degenerate
  std::size_t foldAllowance = 8;
  double maxUncoveredShare = 0.05;
  // Samples no grid vertex is within the threshold of are measured against every image quad
  // when there are at most this many, else with a BVH over the image (the same distances).
  std::size_t fewSamples = 64;
  // The other way, S_n -> M: a centroid or edge midpoint of an image quad farther than this
  // from M pulls the quad's nearest corner not held onto M's point nearest to it (quads
  // stretched over the gaps between the zero-input armadillo's claws: 0.0066 -> 0.0056).
  // Higher than `threshold`, for those quads are long: at 0.003 the armadillo kept 36 folds.
  // 0 measures nothing.
  double imageThreshold = 0.005;
};
struct CaptureResult {
  std::size_t uncovered = 0;  // samples farther than the threshold before the first pass
  std::size_t captured = 0, refused = 0, released = 0;
  std::size_t capturedImage = 0;  // of `captured`, those pulled by the image's samples
  bool skipped = false;  // too many far samples (maxUncoveredShare)
  std::vector<uint8_t> held;  // per grid vertex: captured (and not released)
};
CaptureResult captureUncoveredPoints(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                     const CaptureOptions& options = {});
// Lets go of the captured corners of flipped triangles (clears them in `held`); how many.
std::size_t releaseFoldedCaptures(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                  std::vector<uint8_t>& held);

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
  // repairs local tangles, a few hundred at most in every content and zero-input bake, and its
  // cost grows with them (the Stanford bunny's 800-square polycube with only its two ear loops:
  // 20,869 folds on S_3, 8 s a pass, then 42,000 on S_5, minutes each).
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
  // tangles (every content and zero-input bake's region has under 600), and it costs up to
  // 200 x 20 Gauss-Seidel sweeps of the region (the Stanford bunny's 800-square polycube with
  // only its two ear loops: 5,188 folds, a region of 15,888, over 12 minutes without an end).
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
// The untangling after a capture: its corners held through the vertex moves and Laplacian
// rounds, those then left on a fold let go (capture.released), and the whole untangling run
// again; the plain untangling where nothing was captured.
UntangleResult untangleHoldingCaptures(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                       const UntangleOptions& options, CaptureResult& capture);

// Indices of the flipped grid triangles (two per quad: (q0, q1, q2), (q0, q2, q3)), by the
// test the metrics count.
std::vector<uint32_t> flippedGridTriangles(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map);
// The same test and the angle distortion for one grid triangle, for local repairs; `scale`
// makes the total areas of S_n and its image match (gridAreaScale).
double gridAreaScale(const GridSurface& grid, const MapSamples& map);
struct GridTriangleQuality {
  bool flipped = false;
  double angleDistortion = 0.0;  // 0 when flipped
};
GridTriangleQuality gridTriangleQuality(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                        uint32_t triangle, double scale);

// Beyond the paper: phi relaxed toward an isometry of P onto M (as-rigid-as-possible energy),
// or toward a conformal map, or a blend of the two (conformalBlend), by damped Gauss-Newton
// steps in M's tangent planes, each solved for the whole grid at once and projected back onto
// M; `pinned` grid vertices are held by springs where they are.
// Steps that raise the energy are refused (see map_relaxation.cpp).
struct RelaxationOptions {
  // The pipeline relaxes on the finest S_k with at most coarseVertexBudget grid vertices
  // (about squares x 4^k; k >= 1), then on finerLevels more, and carries phi on to S_n, where
  // the paper's smoothing cleans up after the carrying. A Gauss-Newton step costs about a
  // second per 50k grid vertices on 2 cores. A budget rather than a fixed level: S_3 of
  // spot's 600 squares (38k vertices) took 12 s and S_2 / S_3 2.7 s, with lower distortion
  // and distance; 200-square polycubes keep S_3 / S_4.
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
  // How far each patch pair's own area ratio replaces the global one in the isometry's
  // target (0: one global scale; 1: each patch of P scaled to its patch of M). With one
  // global scale, a part of P smaller than its part of M (a short run of cubes for a long
  // limb) pulls the grid off the part's tip, beyond the last stroke.
  double patchScaleBlend = 0.0;
  // How far the target gives up area for angles: 0 an isometry (ARAP); 1 the similarity nearest
  // to each triangle's Jacobian (as-similar-as-possible: a conformal map, any scale); between,
  // that similarity's scale blended toward the isometry's. Stanford bunny, content strokes:
  // 0 -> angle 1.064, area 1.054; 0.7 -> 1.041, 1.117; 1 -> 1.036, 1.243 and the grid slides.
  double conformalBlend = 0.0;
  // Coverage springs: every mesh vertex farther than coverageThreshold mean grid edges from
  // phi's image pulls the closest point of that image toward it (stiffness relative to a grid
  // vertex's), found again each iteration, so the relaxation cannot leave a thin part
  // uncovered. 0 turns them off. Relaxed Hausdorff distance without -> with: spot 0.046 ->
  // 0.0022, bunny-small 0.0062 -> 0.0040, the armadillo 0.032 -> 0.0054 (but folds).
  double coverageStiffness = 10.0;
  double coverageThreshold = 0.5;
  // Injective: every grid triangle that faces along M at an iteration's start (and whose
  // smaller singular value, isometry 1, is at least barrierMinSingular) is held to a barrier
  // energy instead of the target above: the symmetric Dirichlet energy (|J|^2 + |J^-1|^2)
  // blended by conformalBlend with the angle distortion, both infinite as the triangle
  // degenerates, minimised through SLIM's reweighted proxy; a step is halved until none of them
  // folds. Folded triangles keep the target above until they unfold. Stanford bunny, content
  // strokes at blend 0.8: angle 1.035 / area 1.117 (1.032 / 1.116 with withBarrier()'s
  // carrying) against 1.045 / 1.098 at 0.6 without (whose blend 1 stops at 1.036 / 1.243).
  // The threshold: at 0.1 the automatic cow's relaxation crushed some excluded triangles
  // (area 6.4, 163 folds); at 0.02 it did not (1.12, 0 folds).
  bool injective = false;
  double barrierMinSingular = 0.02;
  bool carryThroughPatches = false;
  // Each Gauss-Newton step is solved by conjugate gradients from zero. A sparse Cholesky
  // factorisation gave the same maps on the content models at four times the cost (0.17 s a
  // factorisation at 25k unknowns, one per refused step too); on the finer levels phi is
  // already right at large scales, so the step is mostly local.
  int cgIterations = 300;
  double cgTolerance = 1e-4;
};
// `options` with the barrier, the way cubist-bake --relax-injective relaxes: phi carried onto
// the finer level through the patch maps and relaxed there for 20 iterations, each step's
// solve cut at 50 conjugate-gradient iterations. The armadillo's S_3 (from its relaxed S_2):
// by closest points 21 folds and Hausdorff 0.0075 after 5 iterations, so its S_5 kept 8 folds
// at 0.0066; through the patch maps 406 folds and 0.0037, after 20 iterations 6, and its S_5
// none at 0.0048. (With the solve cut at 100 or 300, 1 fold at 0.0054; with 10 or 40
// iterations and 300, 6 folds at 0.0065 and 3 at 0.0055: the folds left are few, not stable.)
RelaxationOptions withBarrier(RelaxationOptions options);
struct RelaxationResult {
  int iterations = 0;
  std::size_t pinned = 0, flipsBefore = 0, flipsAfter = 0;
  double energyBefore = 0.0, energyAfter = 0.0;
};
// `quadScale` (per grid quad, optional) scales the isometry's target there relative to the
// global scale that makes P's area M's; the pipeline gives each quad its patch pair's
// (A_M / A_P)^(patchScaleBlend / 2) over the same power of the global ratio.
RelaxationResult relaxMap(const TriangleMesh& mesh, const SurfaceQuery& meshQuery, const GridSurface& grid,
                          MapSamples& map, const std::vector<uint32_t>& pinned, const RelaxationOptions& options = {},
                          const std::vector<double>& quadScale = {});

// The grid vertex nearest to each point on P (duplicates removed).
std::vector<uint32_t> nearestGridVertices(const GridSurface& grid, const std::vector<glm::dvec3>& points);

// Beyond the paper: lowers sum over grid triangles of A_P (angle + areaWeight * area
// distortion) by moving grid vertices along M (see map_optimization.cpp); flip-free moves only.
struct OptimizationOptions {
  int maxSweeps = 60;
  double areaWeight = 1.0;
  double maxStep = 0.25;         // first trial step, in units of the vertex's mean edge length
  double minImprovement = 1e-4;  // stop when a sweep lowers the energy by less than this share
};
struct OptimizationResult {
  int sweeps = 0;
  double energyBefore = 0.0, energyAfter = 0.0;
};
OptimizationResult optimizeMap(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                               const OptimizationOptions& options = {});

// phi on a finer grid (same polycube, more levels) from phi on a coarser one.
MapSamples prolongateMap(const TriangleMesh& mesh, const GridSurface& coarse, const MapSamples& coarseMap,
                         const GridSurface& fine);
// The same through the patch maps: each coarse vertex's image carried back to P (the patch
// maps' inverse), those points interpolated over each coarse quad on P, and carried to M by the
// patch maps. `polycubeQuery` is over the segmentation's polycube surface.
MapSamples prolongateThroughPatches(const PatchParameterization& patches, const SurfaceQuery& polycubeQuery,
                                    const TriangleMesh& mesh, const GridSurface& coarse, const MapSamples& coarseMap,
                                    const GridSurface& fine);

// Paper's metrics on S_n -> M, each 1 for an isometry (after scaling to equal total area).
struct MapMetrics {
  double angleDistortion = 0.0;  // area-weighted mean of (s1/s2 + s2/s1) / 2
  double areaDistortion = 0.0;   // area-weighted mean of (s1 s2 + 1/(s1 s2)) / 2
  std::size_t flippedElements = 0, elements = 0;
  double hausdorff = 0.0;        // max of both one-sided distances, relative to M's bbox diagonal
  double meshToGrid = 0.0, gridToMesh = 0.0;
  std::size_t unfoldedFlipped = 0, unfoldedMeasured = 0;  // unfoldedFlips(), set by the pipeline
};
MapMetrics distortionMetrics(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map);
void measureHausdorff(const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                      const GridSurface& grid, const MapSamples& map, MapMetrics& metrics);

// Beyond the paper: grid triangles turned over on M itself, not only against its normals.
// The flip test of the metrics compares a grid triangle's chord with M's normals at its
// corners; across a sharp crease a triangle turned over in the surface can still face them
// (the zero-input knight: 160 such against the 1 it counts). Here a triangle whose corners lie
// on one of M's triangles, or on two sharing an edge, is laid flat in the plane of its first
// corner's triangle (the other turned about the shared edge into it) and tested there; one
// whose corners lie on three triangles, or on two meeting at a vertex, is not measured.
struct UnfoldedFlips {
  std::vector<uint32_t> flipped;  // grid triangles, increasing (2q, 2q + 1 for quad q)
  std::size_t measured = 0;
};
UnfoldedFlips unfoldedFlips(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map);
// The same test for one grid triangle; nothing where it is not measured.
std::optional<bool> gridTriangleTurnedOverOnM(const TriangleMesh& mesh, const GridSurface& grid, const MapSamples& map,
                                              uint32_t triangle);

// Beyond the paper: each fold the metrics' test still counts after the untangling (and the
// untangling on M, below) is laid out again in a chart of M around it. M's triangles within a few rings of those under
// the fold (as many as still make a disc) get the patch maps' harmonic map to the unit disc;
// the grid vertices connected to the fold within a circle of that chart around it (captured
// ones excepted) get Tutte's embedding there, their other neighbours held, and are carried
// back onto M through the chart; the untangling then takes what crosses a sharp crease against
// M's normals. Kept, at the first circle that works, if fewer grid triangles are flipped by the
// metrics' test and no more are turned over on M (unfoldedFlips). The zero-input knight's last
// fold sat at a saddle whose angles sum to 484 degrees, where the grid was folded on M in 19-22
// triangles around it, most of which the metrics' test passes.
struct ChartRepairOptions {
  std::vector<double> radii = {0.1, 0.2, 0.35, 0.5, 0.7};  // of the way from the fold to the chart's edge
  int chartRings = 3;                // rings of M's triangles around the fold's, at most once a disc
  int maxChartRings = 12;            // the most rings searched for a first disc
  int sweeps = 3000;                 // Gauss-Seidel sweeps toward Tutte's embedding
  // Each layout carried back costs an untangling and two counts over S_n: more folds than
  // maxFolds are left as the untangling left them, and no more than maxTrials layouts are
  // carried back in all.
  std::size_t maxFolds = 50;
  std::size_t maxTrials = 20;
};
struct ChartRepairResult {
  std::size_t before = 0, after = 0;  // flipped by the metrics' test
  std::size_t repaired = 0;           // folds whose chart was kept
  std::size_t trials = 0;             // layouts carried back onto M
};
ChartRepairResult repairFoldsInCharts(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                      const ChartRepairOptions& options = {}, const UntangleOptions& untangling = {},
                                      const std::vector<uint8_t>& held = {});

// After the untangling (beyond the paper): the triangles turned over on M (unfoldedFlips),
// most of which the metrics' test passes, opened by the untangling's vertex moves judged by
// both tests; the folds that leaves for the metrics' test (a triangle opened on M can face
// away from M's normals across a crease) untangled again; kept if fewer triangles are flipped
// by either test than before and no more by the metrics' test (zero-input, 5 levels: the cow
// 30 -> 0 and both armadillos 1 -> 0, their other metrics the same). Where that raises the
// metrics' count, its folds are first laid out again in charts of M (repairFoldsInCharts,
// given `charts`): the knight's 160 -> 12 turned over on M, its count by the metrics' test
// 1 -> 2 -> 0.
struct SurfaceUntangleResult {
  std::size_t before = 0, after = 0;  // flipped by either test
  bool kept = false;
  std::size_t chartRepaired = 0;      // folds laid out again in charts on the way (if kept)
};
SurfaceUntangleResult untangleOnSurface(const TriangleMesh& mesh, const GridSurface& grid, MapSamples& map,
                                        const UntangleOptions& options = {}, const std::vector<uint8_t>& held = {},
                                        const ChartRepairOptions* charts = nullptr);

// S_n with phi's positions, as a quad mesh on M.
QuadMesh mappedGrid(const GridSurface& grid, const MapSamples& map);

}  // namespace cubist
