#pragma once
// A tiny OFF reader for these tests only (triangles only, no comments), so that they do not
// depend on the baker's mesh loader.
#include <fstream>
#include <stdexcept>
#include <string>

#include "cubist/engine/mesh.h"

namespace cubist::test {

inline TriangleMesh readOff(const std::string& path) {
  std::ifstream in(path);
  std::string magic;
  std::size_t vertexCount = 0, faceCount = 0, edgeCount = 0;
  if (!(in >> magic >> vertexCount >> faceCount >> edgeCount) || magic != "OFF")
    throw std::runtime_error("cannot read OFF header of " + path);
  TriangleMesh mesh;
  mesh.positions.resize(vertexCount);
  for (auto& p : mesh.positions) in >> p.x >> p.y >> p.z;
  mesh.triangles.resize(faceCount);
  for (auto& t : mesh.triangles) {
    int n = 0;
    in >> n >> t[0] >> t[1] >> t[2];
    if (n != 3) throw std::runtime_error("non-triangle face in " + path);
  }
  if (!in) throw std::runtime_error("truncated OFF file " + path);
  return mesh;
}

}  // namespace cubist::test
