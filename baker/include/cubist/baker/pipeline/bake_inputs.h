#pragma once
// The bake's inputs loaded and checked: meshes, strokes (from a file, made, or none), morph
// targets; and the map options they and the settings give.
#include <filesystem>
#include <optional>
#include <string>

#include "cubist/baker/pipeline/bake.h"

namespace cubist {

std::string textHash(const std::string& bytes);  // "xxh3:" and 16 hex digits
std::string contentHash(const std::filesystem::path& path);

// Throws InputError naming the polycube and the mesh when their genera differ.
void checkGenus(const BakeSettings& settings, const PolycubeSurface& surface, const std::filesystem::path& meshPath,
                int genus);

MeshStage loadMeshStage(const BakeSettings& settings, const std::filesystem::path& path);

// Strokes from a file (or none), or the automatic ones (`generated` holds their text).
struct StrokeSource {
  std::optional<std::filesystem::path> path;
  const std::string* generated = nullptr;
};
StrokeStage loadStrokeStage(const BakeSettings& settings, const StrokeSource& source, const TriangleMesh& mesh,
                            const TriangleMesh& polycubeTriangles, int genus);

// Strokes already parsed (the editor's sketch), loaded as a file named `name` would be: the
// tunnel loops appended and everything snapped onto M and P, so that the editor and the bake
// cannot disagree on them.
StrokeStage loadSketchedStrokeStage(const BakeSettings& settings, StrokeFile file, const std::string& name,
                                    const TriangleMesh& mesh, const TriangleMesh& polycubeTriangles, int genus);

// A morph target's mesh, strokes and painted weights, checked against the first mesh's polycube.
MorphStage loadMorphStage(const BakeSettings& settings, const MorphInput& input, const PolycubeStage& polycube,
                          const TriangleMesh& polycubeTriangles);

// The map's settings for a polycube: one set of defaults, chosen by what the polycube is (see
// docs/design/relaxation.md). An automatic polycube lies within a cell of M: its lattice
// vertices, paired with M along their normals, are samples beside any strokes, and the plain
// relaxation has nothing to slide off. A hand-made one is coarse against M's shape (limbs as
// short runs of cubes): the patch maps' discs get stretch-minimising reweightings, so limb ends
// are not compressed, and the relaxation keeps every unfolded grid triangle unfolded.
PolycubeMapOptions mapOptionsFor(const BakeSettings& settings, const Polycube& mapPolycube);

// Stretch-minimising reweightings of the patch maps' discs on a hand-made polycube.
inline constexpr int kHandMadeStretchIterations = 4;

// A hand-made polycube baked without strokes: samples per cell edge where its fit onto M
// puts them (polycube_fit.h). 1: the lattice vertices alone. 2 on bunny-small's 40-cell test
// polycube: 84 folds and Hausdorff 0.0164 against none and 0.0026.
inline constexpr int kFittedSamplesPerCellEdge = 1;

}  // namespace cubist
