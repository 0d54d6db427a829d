#pragma once
// --debug-dir: files a person opens in a mesh viewer to see what the baker saw.
#include <filesystem>

#include "cubist/baker/map/grid_surface.h"
#include "cubist/engine/mesh.h"

namespace cubist {

struct SnappedStrokes;
struct Segmentation;


// Writes mesh.obj (M as loaded and repaired), polycube-surface.obj (P's quads) and, when
// strokes are given, strokes-mesh.obj / strokes-polycube.obj (the snapped paths as polylines).
void writeDebugOutput(const std::filesystem::path& directory, const TriangleMesh& mesh,
                      const QuadMesh& polycubeSurface, const SnappedStrokes* strokes);

// segmentation-mesh.ply and segmentation-polycube.ply: each surface's triangles coloured by
// patch (matched patches share a colour), so a person can see where the two differ.
void writeSegmentationDebug(const std::filesystem::path& directory, const Segmentation& segmentation);

// A triangle mesh with one RGB colour per face, as ASCII PLY.
void writeColouredPly(const std::filesystem::path& path, const TriangleMesh& mesh,
                      const std::vector<std::array<uint8_t, 3>>& faceColours);

// A stable, well-spread colour for an integer id.
std::array<uint8_t, 3> colourForId(uint32_t id);

// grid-sn.obj (S_n on M) and grid-sn.cubist, whose quads carry their patch, so that
// `cubist-view grid-sn.cubist --base --color patches` shows the map by patch.
// `segmentedPolycube` is the refined P the segmentation was made on.
void writeDebugGrid(const std::filesystem::path& directory, const GridSurface& grid, const MapSamples& map,
                    const Segmentation& segmentation, const TriangleMesh& segmentedPolycube);

}  // namespace cubist
