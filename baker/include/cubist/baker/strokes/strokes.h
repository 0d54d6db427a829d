#pragma once
// Strokes S (docs/design/pipeline.md, "strokes.json"): paired sketches on the mesh M and the
// polycube P.
// Each point snaps to its surface and consecutive points are joined by shortest paths, so the
// strokes become vertex paths on M and on a refined P; strokes that cross are split there.
//
// Paths: the snapped points are inserted as mesh vertices (splitting the triangle, or the
// edge, they lie in) and joined by Dijkstra over the vertex-edge graph with Euclidean edge
// lengths. On P each triangle is first refined n x n (8 by default), so a square becomes an
// 8 x 8 grid and paths are not forced along the cube edges; graph paths on that grid are
// within a few percent of geodesic length. Because paths run along edges, two strokes can
// only cross at a shared vertex; that is where they are split.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

inline constexpr int kStrokesFormatVersion = 1;

struct StrokeControlPoint {
  glm::dvec3 mesh{0.0};
  glm::dvec3 polycube{0.0};
};

struct StrokeSpec {
  std::string name;  // may be empty
  bool closed = false;
  bool generated = false;  // made by the baker (a tunnel loop), not read from strokes.json
  std::vector<glm::dvec3> meshPoints;
  std::vector<glm::dvec3> polycubePoints;  // the count may differ from meshPoints
};

struct StrokeFile {
  std::vector<StrokeControlPoint> controlPoints;  // none or exactly two
  std::vector<StrokeSpec> strokes;
  // Fields of older files that carried map settings (relax, stretch, lattice_samples, ...):
  // strokes are artist data, so they are read past, and the bake warns once for each.
  std::vector<std::string> ignoredSettings;
};

// Parse and validate strokes.json. Throws InputError naming the file, the stroke (index and
// name) and the field for bad JSON, an unknown format or version, ill-typed fields, a stroke
// with points on one side only, too few points, or a control_points count other than 0 or 2.
StrokeFile readStrokes(const std::filesystem::path& path);
StrokeFile parseStrokes(std::string_view json, const std::string& sourceName);
// The file as readStrokes reads it back (strokes and control points; never the ignored
// settings, and never generated strokes, which the bake makes again).
std::string strokesJson(const StrokeFile& file);

struct StrokeOptions {
  double snapToleranceFraction = 0.02;  // of each surface's bounding-box diagonal
  int polycubeRefinement = 8;           // each polycube triangle is refined n x n
};

struct SurfaceStroke {
  std::string name;               // the stroke's name, with "/k" for the k-th piece of a split
  bool closed = false;            // a closed stroke's last vertex connects to its first
  std::size_t sourceStroke = 0;   // index into StrokeFile::strokes
  bool generated = false;         // StrokeSpec::generated of the source stroke
  std::vector<uint32_t> vertices; // path over the returned surface's vertices
  std::vector<glm::dvec3> points; // their positions
};

struct StrokeCrossing {
  std::vector<std::size_t> strokes;  // source strokes meeting there (sorted, repeats = self-crossing)
  uint32_t meshVertex = 0, polycubeVertex = 0;
  glm::dvec3 meshPoint{0.0}, polycubePoint{0.0};
};

struct SnappedStrokes {
  TriangleMesh mesh;      // M with the snapped points inserted as vertices
  TriangleMesh polycube;  // P refined, with the snapped points inserted
  std::vector<SurfaceStroke> meshStrokes, polycubeStrokes;  // after splits, paired by index
  std::size_t crossingCount = 0;
  std::vector<StrokeCrossing> crossings;
  std::vector<std::pair<glm::dvec3, glm::dvec3>> controlPoints;  // snapped (mesh, polycube)
};

// Throws InputError naming the stroke and point for a point farther from its surface than the
// tolerance, and naming both strokes when a crossing on M has no counterpart on P (or the
// strokes meet in a different order), or when two strokes run along the same edges.
SnappedStrokes snapStrokes(const StrokeFile& strokes, const TriangleMesh& mesh, const TriangleMesh& polycube,
                           const StrokeOptions& options = {}, const std::string& sourceName = "strokes.json");

// ---- building blocks (strokes_snap.cpp) ----------------------------------------------------

// Each triangle split into n x n similar triangles; vertices on shared edges are shared.
TriangleMesh refineTriangles(const TriangleMesh& mesh, int n);

// One side's input to traceStrokes: points per stroke, and names for messages.
struct StrokeSideInput {
  std::string side;                              // "mesh" or "polycube"
  std::vector<std::vector<glm::dvec3>> strokes;  // points per stroke
  std::vector<bool> closed;
  std::vector<std::string> labels;               // e.g. "stroke 2 ('left-ear')"
  std::vector<glm::dvec3> controlPoints;
  double tolerance = 0.0;                        // absolute snap distance
};

struct TracedStrokes {
  TriangleMesh mesh;                          // the surface with the snapped points inserted
  std::vector<std::vector<uint32_t>> paths;   // per stroke; a closed path does not repeat its start
  std::vector<glm::dvec3> controlPoints;      // snapped
};

// Snaps every point onto `surface`, inserts it as a vertex and joins consecutive points by
// shortest vertex-edge paths (without back-and-forth spurs).
TracedStrokes traceStrokes(const TriangleMesh& surface, const StrokeSideInput& input, const std::string& sourceName);

}  // namespace cubist
