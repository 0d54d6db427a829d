#include "cubist/baker/export/debug_output.h"
#include "cubist/baker/common/obj_writer.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/asset.h"


#include <cmath>
#include <sstream>
#include <system_error>

#include "cubist/baker/segmentation/segmentation.h"
#include "cubist/baker/strokes/strokes.h"
#include "cubist/engine/atomic_file.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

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

// S_n on M as an asset whose quads carry their patch id, so that
// `cubist-view grid-sn.cubist --color patches` shows the map coloured by patch.
void writeGridAsset(const std::filesystem::path& path, const GridSurface& grid, const MapSamples& map,
                    const Segmentation& segmentation, const SurfaceQuery& polycubeQuery) {
  Asset asset;
  for (const glm::dvec3& p : map.position) asset.base.positions.emplace_back(p);
  asset.base.quads = grid.domain.quads;
  for (const auto& q : grid.domain.quads) {
    const auto& P = grid.domain.positions;
    const auto onP = polycubeQuery.closestPoint(0.25 * (P[q[0]] + P[q[1]] + P[q[2]] + P[q[3]]));
    asset.base.quadSquare.push_back(segmentation.polycubeTrianglePatch[onP->triangle]);
  }
  asset.metadataJson = R"({"generator":"cubist-bake --debug-dir","content":"S_n on M, quads by patch"})";
  writeAsset(path, asset);
}

}  // namespace

std::array<uint8_t, 3> colourForId(uint32_t id) {
  // Golden-ratio hue steps keep neighbouring ids apart; saturation and value stay high.
  const double hue = std::fmod(0.1 + 0.618033988749895 * double(id), 1.0) * 6.0;
  const double f = hue - std::floor(hue), v = 0.95, s = 0.65;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  glm::dvec3 rgb;
  switch (int(hue)) {
    case 0: rgb = {v, t, p}; break;
    case 1: rgb = {q, v, p}; break;
    case 2: rgb = {p, v, t}; break;
    case 3: rgb = {p, q, v}; break;
    case 4: rgb = {t, p, v}; break;
    default: rgb = {v, p, q}; break;
  }
  return {uint8_t(rgb.x * 255), uint8_t(rgb.y * 255), uint8_t(rgb.z * 255)};
}

void writeColouredPly(const std::filesystem::path& path, const TriangleMesh& mesh,
                      const std::vector<std::array<uint8_t, 3>>& faceColours) {
  std::ostringstream out;
  out.precision(9);
  out << "ply\nformat ascii 1.0\nelement vertex " << mesh.positions.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << mesh.triangles.size()
      << "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const glm::dvec3& p : mesh.positions) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const auto& c = faceColours[t];
    out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << ' ' << int(c[0]) << ' ' << int(c[1]) << ' ' << int(c[2]) << '\n';
  }
  writeFileAtomically(path, out.str());
}

void writeSegmentationDebug(const std::filesystem::path& directory, const Segmentation& segmentation) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  // Before pairing (an inconsistent segmentation) P's patch ids are its own: colours then
  // show each surface's regions, not a correspondence.
  const auto colours = [](const std::vector<uint32_t>& patchOf) {
    std::vector<std::array<uint8_t, 3>> c;
    for (uint32_t p : patchOf) c.push_back(colourForId(p));
    return c;
  };
  writeColouredPly(directory / "segmentation-mesh.ply", *segmentation.mesh.surface, colours(segmentation.meshTrianglePatch));
  writeColouredPly(directory / "segmentation-polycube.ply", *segmentation.polycube.surface,
                   colours(segmentation.polycubeTrianglePatch));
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

void writeDebugGrid(const std::filesystem::path& directory, const GridSurface& grid, const MapSamples& map,
                    const Segmentation& segmentation, const TriangleMesh& segmentedPolycube) {
  writeObj(directory / "grid-sn.obj", mappedGrid(grid, map));
  writeGridAsset(directory / "grid-sn.cubist", grid, map, segmentation, SurfaceQuery(segmentedPolycube));
}

}  // namespace cubist
