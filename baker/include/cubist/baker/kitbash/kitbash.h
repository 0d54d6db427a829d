#pragma once
// Kit-bashing (paper section 4.1): a new model glued from parts of polycube-mapped ones, cut and
// matched in the polycube domain. Each part's map is made as a bake makes it; the new polycube
// P' is the union of the placed kept cells; the new mesh M' is P's surface refined
// 2^meshLevels times per square, every vertex placed through the map of the part its square
// comes from. Where two parts meet, the same vertex of M' is evaluated through both maps, so the
// seam has no gap by construction; each part's surface is first aligned to those placed before it
// by a least-squares similarity over the seam vertices, the seam's vertices are then put at the
// midpoints, and a fading Laplacian smoothing over a few rings removes the crease. The result is
// an ordinary bake input: M', P' and strokes for them (docs/design/kitbash.md).
#include <cstddef>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

#include "cubist/baker/kitbash/kitbash_recipe.h"
#include "cubist/baker/map/metrics.h"
#include "cubist/baker/pipeline/bake_settings.h"
#include "cubist/baker/pipeline/warnings.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/engine/mesh.h"
#include "cubist/engine/polycube.h"

namespace cubist {

struct KitbashOptions {
  // The seam's move to the midpoints is spread over this many rings of M' on each side (0: one
  // square, 2^meshLevels rings), as a harmonic displacement solved by this many Jacobi steps
  // (enough for a band of a square's width at the default levels).
  int blendRings = 0;
  int blendSteps = 200;
  // The crease smoothing: vertices within this many rings of M' (of 2^meshLevels a square) of the
  // seam move, by a weight falling linearly from 1 on the seam to 0 past the last ring. Eight rings
  // is a square at the default mesh levels: on the content example, 4 rings and 30 steps left the
  // seam folded (161 degrees across it), 8 rings and 60 steps 76 degrees (docs/design/kitbash.md).
  int smoothingRings = 8;
  int smoothingSteps = 60;       // umbrella steps, each moving a vertex by step * weight toward its neighbours' mean
  double smoothingStep = 0.5;
  // The similarity alignment needs the seam to span a plane: below this ratio of its second to
  // its first principal spread the user's placement is kept as it is.
  double minSeamSpread = 0.05;
  // The alignment's rotation is pulled toward the placement's by this many times the seam's own
  // weight: the two sides of a seam are different curves (an ear's base and the head it goes on),
  // and fitted alone their shapes can turn a part far from where the artist put it.
  double placementWeight = 1.0;
};

// x -> scale * rotation * x + translation: a part's mesh into M's space.
struct Similarity {
  double scale = 1.0;
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};
  glm::dvec3 operator()(const glm::dvec3& x) const { return scale * (rotation * x) + translation; }
};

struct KitbashPartResult {
  std::string name;
  MapMetrics map;                 // the part's own polycube map, as its own bake makes it
  Similarity placed, aligned;     // the placement's similarity, and the one after the alignment
  double seamResidual = 0.0;      // RMS distance of its seam points to the others' after the alignment
  std::size_t keptCells = 0, squares = 0, seamVertices = 0, strokesKept = 0, strokesDropped = 0;  // squares: of P'

};

struct KitbashResult {
  Polycube polycube;           // P'
  PolycubeSurface surface;
  TriangleMesh mesh;           // M', closed and manifold, of P's genus
  std::vector<uint32_t> vertexPart;   // per vertex of M': the part whose map placed it (the first, on a seam)
  std::vector<uint8_t> seamVertex;    // per vertex of M': 1 on a seam between two parts
  StrokeFile strokes;          // the parts' strokes that lie on their kept squares, and the seam loops
  std::size_t seamStrokes = 0;
  std::vector<KitbashPartResult> parts;
  std::string polycubeJson, strokesJson;  // what parsing gives `polycube` and `strokes`

  nlohmann::json report() const;
};

// The largest dihedral angle (radians, 0 = flat) over the edges of `mesh` between two triangles
// that each touch a seam vertex, and over those whose triangles are all within `rings` rings of
// the seam but touch none of it: the crease measure of the tests and the report.
struct SeamCrease {
  double acrossSeam = 0.0, nearSeam = 0.0;
};
SeamCrease seamCrease(const TriangleMesh& mesh, const std::vector<uint8_t>& seamVertex, int rings);

// Every check first (the recipe against the parts' polycubes, the placed cells' union), then the
// parts' maps and the assembly. Throws InputError with one line naming the recipe, the part and
// the cell. `settings` gives what a bake of each part would take (levels, snap tolerance, the mesh
// repairs); nothing is written.
KitbashResult assembleKitbash(const KitbashRecipe& recipe, const BakeSettings& settings,
                              const KitbashOptions& options, WarningSink& warnings);

// cubist-bake --kitbash: assembles, writes NAME.obj, NAME.polycube.json and NAME.strokes.json
// beside settings.outputPath, and bakes them as `cubist-bake --mesh NAME.obj --polycube ...` would
// (so a re-bake from the written files gives the same bytes); the report gets a "kitbash" section.
// Where anything fails, nothing is left written.
void runKitbashBake(const std::filesystem::path& recipePath, BakeSettings settings);

// Where the kit-bash writes M', P' and their strokes.
std::filesystem::path kitbashMeshPath(const std::filesystem::path& asset);

}  // namespace cubist
