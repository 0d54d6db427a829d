#include "cubist/baker/common/obj_writer.h"

#include <sstream>

#include "cubist/engine/atomic_file.h"

namespace cubist {
namespace {

void writeVertices(std::ostringstream& out, const std::vector<glm::dvec3>& positions) {
  out.precision(9);
  for (const glm::dvec3& p : positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
}

template <std::size_t N>
void writeFaces(std::ostringstream& out, const std::vector<std::array<uint32_t, N>>& faces) {
  for (const auto& face : faces) {
    out << 'f';
    for (uint32_t v : face) out << ' ' << v + 1;
    out << '\n';
  }
}

}  // namespace

void writeObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  std::ostringstream out;
  writeVertices(out, mesh.positions);
  writeFaces(out, mesh.triangles);
  writeFileAtomically(path, out.str());
}

void writeObj(const std::filesystem::path& path, const QuadMesh& mesh) {
  std::ostringstream out;
  writeVertices(out, mesh.positions);
  writeFaces(out, mesh.quads);
  writeFileAtomically(path, out.str());
}

}  // namespace cubist
