#pragma once
// --debug-dir: files a person opens in a mesh viewer to see what the baker saw.
#include <filesystem>

#include "cubist/engine/mesh.h"

namespace cubist {

struct SnappedStrokes;

void writeObj(const std::filesystem::path& path, const TriangleMesh& mesh);
void writeObj(const std::filesystem::path& path, const QuadMesh& mesh);

// Writes mesh.obj (M as loaded and repaired), polycube-surface.obj (P's quads) and, when
// strokes are given, strokes-mesh.obj / strokes-polycube.obj (the snapped paths as polylines).
void writeDebugOutput(const std::filesystem::path& directory, const TriangleMesh& mesh,
                      const QuadMesh& polycubeSurface, const SnappedStrokes* strokes);

}  // namespace cubist
