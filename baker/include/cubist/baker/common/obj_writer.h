#pragma once
// Triangle and quad meshes as Wavefront OBJ (positions and faces only), written atomically.
#include <filesystem>

#include "cubist/engine/mesh.h"

namespace cubist {

void writeObj(const std::filesystem::path& path, const TriangleMesh& mesh);
void writeObj(const std::filesystem::path& path, const QuadMesh& mesh);

}  // namespace cubist
