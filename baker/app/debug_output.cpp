#include "cubist/baker/debug_output.h"

#include <sstream>
#include <system_error>

#include "cubist/baker/strokes.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/error.h"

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

void writeStrokeLines(const std::filesystem::path& path, const std::vector<SurfaceStroke>& strokes) {
  std::ostringstream out;
  out.precision(9);
  std::size_t next = 1;
  for (const SurfaceStroke& stroke : strokes) {
    out << "o " << (stroke.name.empty() ? "stroke" : stroke.name) << '\n';
    const std::size_t first = next;
    for (const glm::dvec3& p : stroke.points) {
      out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
      ++next;
    }
    out << 'l';
    for (std::size_t i = first; i < next; ++i) out << ' ' << i;
    if (stroke.closed && next - first > 2) out << ' ' << first;
    out << '\n';
  }
  writeFileAtomically(path, out.str());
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

void writeDebugOutput(const std::filesystem::path& directory, const TriangleMesh& mesh,
                      const QuadMesh& polycubeSurface, const SnappedStrokes* strokes) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    throw InputError(directory.string() + ": cannot create the debug folder (" + error.message() +
                     "); choose another --debug-dir");
  }
  writeObj(directory / "mesh.obj", mesh);
  writeObj(directory / "polycube-surface.obj", polycubeSurface);
  if (strokes) {
    writeStrokeLines(directory / "strokes-mesh.obj", strokes->meshStrokes);
    writeStrokeLines(directory / "strokes-polycube.obj", strokes->polycubeStrokes);
  }
}

}  // namespace cubist
