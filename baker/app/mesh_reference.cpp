// cubist-mesh-reference: what a game would ship instead of a Cubist asset. M, loaded and cleaned
// as cubist-bake loads it, simplified by meshoptimizer to a fixed series of triangle counts; each
// level's size as an indexed triangle mesh and its two-sided distance to M, measured as the bake
// measures its own surfaces (common/surface_distance.h). One JSON object on stdout. With
// --write-levels DIR, M and every level also go to DIR as binary PLY, with DIR/levels.json
// listing them, for cubist-view --bench-scene to draw beside the asset.
#include <meshoptimizer.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/pipeline/bake_inputs.h"
#include "cubist/engine/error.h"

namespace {

// The triangle counts tried, as fractions of M's: halving, down to where a mesh of a few
// hundred thousand triangles is a few thousand.
constexpr double kRatios[] = {1.0, 1.0 / 2, 1.0 / 4, 1.0 / 8, 1.0 / 16, 1.0 / 32, 1.0 / 64, 1.0 / 128};

constexpr const char* kBytesRule =
    "12 bytes per vertex (float positions) + 6 per triangle (16-bit indices) when there are at most 65536 "
    "vertices, else 12 per triangle (32-bit indices)";

std::size_t meshBytes(std::size_t vertices, std::size_t triangles) {
  return 12 * vertices + (vertices <= 65536 ? 6 : 12) * triangles;
}

// M simplified towards `ratio` of its triangles, its vertices compacted to the ones it uses.
cubist::TriangleMesh simplified(const cubist::TriangleMesh& mesh, const std::vector<float>& positions,
                                const std::vector<unsigned>& indices, double ratio) {
  const std::size_t target = std::max<std::size_t>(3, 3 * std::size_t(ratio * double(mesh.triangles.size())));
  std::vector<unsigned> kept(indices.size());
  // The count decides where it stops, not meshoptimizer's error bound (1 = the mesh's whole
  // extent). No border to lock: M is closed (mesh_input.h).
  kept.resize(meshopt_simplify(kept.data(), indices.data(), indices.size(), positions.data(), mesh.positions.size(),
                               3 * sizeof(float), target, 1.0f, 0, nullptr));
  std::vector<unsigned> remap(mesh.positions.size());
  const std::size_t vertices = meshopt_optimizeVertexFetchRemap(remap.data(), kept.data(), kept.size(), remap.size());
  cubist::TriangleMesh out;
  // The kept vertices are M's own, in double: the float a game stores moves them by about
  // 1e-7 of the diagonal, far below any level's distance.
  out.positions.resize(vertices);
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] != ~0u) out.positions[remap[v]] = mesh.positions[v];
  for (std::size_t i = 0; i + 2 < kept.size(); i += 3)
    out.triangles.push_back({remap[kept[i]], remap[kept[i + 1]], remap[kept[i + 2]]});
  return out;
}

struct MeasuredLevel {
  double ratio = 1.0;
  cubist::TriangleMesh mesh;
  cubist::SurfaceDistance distance;
};

// The levels in kRatios order, stopping where nothing is left.
std::vector<MeasuredLevel> measureLevels(const cubist::TriangleMesh& mesh) {
  std::vector<float> positions;
  for (const glm::dvec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) positions.push_back(float(p[k]));
  std::vector<unsigned> indices;
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  const cubist::SurfaceQuery meshQuery(mesh);
  std::vector<MeasuredLevel> levels;
  for (const double ratio : kRatios) {
    cubist::TriangleMesh level = simplified(mesh, positions, indices, ratio);
    if (level.triangles.empty()) break;  // nothing left to measure (a mesh of a few triangles)
    const cubist::SurfaceDistance d =
        cubist::measureSurfaceDistance(mesh, meshQuery, level, cubist::DistanceStatistics::largestAndRms);
    levels.push_back({ratio, std::move(level), d});
  }
  return levels;
}

nlohmann::ordered_json levelsJson(const std::vector<MeasuredLevel>& levels) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const MeasuredLevel& level : levels) {
    const cubist::SurfaceDistance& d = level.distance;
    out.push_back({{"ratio", level.ratio},
                   {"triangles", level.mesh.triangles.size()},
                   {"vertices", level.mesh.positions.size()},
                   {"bytes", meshBytes(level.mesh.positions.size(), level.mesh.triangles.size())},
                   {"hausdorff", d.hausdorff},
                   {"mesh_to_reference", d.meshToSurface},
                   {"reference_to_mesh", d.surfaceToMesh},
                   {"rms", d.rms}});
  }
  return out;
}

void putU32(std::string& out, uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}

// Binary little-endian PLY in the one layout cubist-view's reader takes (runtime/src/
// reference_mesh.h): float x, y, z per vertex; a uchar-counted list of uint indices per face.
// Bytes are laid out one by one, so the file is the same on any host.
void writePly(const std::filesystem::path& path, const cubist::TriangleMesh& mesh) {
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(mesh.positions.size()) +
                      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                      std::to_string(mesh.triangles.size()) +
                      "\nproperty list uchar uint vertex_indices\nend_header\n";
  bytes.reserve(bytes.size() + 12 * mesh.positions.size() + 13 * mesh.triangles.size());
  for (const glm::dvec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) {
      const float f = float(p[k]);
      uint32_t bits = 0;
      std::memcpy(&bits, &f, sizeof(bits));
      putU32(bytes, bits);
    }
  for (const auto& t : mesh.triangles) {
    bytes.push_back(3);
    for (const uint32_t v : t) putU32(bytes, v);
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(bytes.data(), std::streamsize(bytes.size()));
  file.close();
  if (!file) throw cubist::InputError(path.string() + ": cannot be written");
}

// DIR/input.ply (M as the bake sees it: cleaned, holes filled where asked), DIR/level-K.ply per
// level, and DIR/levels.json naming them with each level's Hausdorff distance to M, in M's units
// and of its diagonal. The input mesh's content hash is the one the bake records in the asset
// (META inputs.mesh), so a reader can tell which asset the levels belong to.
void writeLevels(const std::filesystem::path& dir, const cubist::MeshStage& stage, const cubist::BakeSettings& settings,
                 const std::vector<MeasuredLevel>& levels) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw cubist::InputError(dir.string() + ": cannot create the folder (" + error.message() + ")");
  const cubist::TriangleMesh& mesh = stage.loaded.mesh;
  const double diagonal = cubist::boundingBox(mesh.positions).diagonal();
  writePly(dir / "input.ply", mesh);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const std::string file = "level-" + std::to_string(k) + ".ply";
    writePly(dir / file, levels[k].mesh);
    list.push_back({{"file", file},
                    {"ratio", levels[k].ratio},
                    {"triangles", levels[k].mesh.triangles.size()},
                    {"vertices", levels[k].mesh.positions.size()},
                    {"hausdorff", levels[k].distance.hausdorff * diagonal},
                    {"hausdorff_relative", levels[k].distance.hausdorff}});
  }
  const nlohmann::ordered_json out = {
      {"format", "cubist-mesh-levels"},
      {"version", 1},
      {"mesh", stage.path.string()},
      {"mesh_content_hash", stage.contentHash},
      {"fill_holes", settings.fillHoles},
      {"largest_component", settings.largestComponent},
      {"repair", settings.repair},
      {"diagonal", diagonal},
      {"hausdorff_note", "hausdorff: the level's two-sided distance to input.ply in the mesh's units; "
                         "hausdorff_relative: the same of the input's bounding-box diagonal"},
      {"input", {{"file", "input.ply"}, {"triangles", mesh.triangles.size()}, {"vertices", mesh.positions.size()}}},
      {"levels", list}};
  std::ofstream file(dir / "levels.json", std::ios::trunc);
  file << out.dump(2) << '\n';
  file.close();
  if (!file) throw cubist::InputError((dir / "levels.json").string() + ": cannot be written");
}

// The level with the fewest triangles within `maxHausdorff`, or null.
nlohmann::ordered_json smallestWithin(const nlohmann::ordered_json& levels, double maxHausdorff) {
  nlohmann::ordered_json best = nullptr;
  for (const auto& level : levels)
    if (level["hausdorff"].get<double>() <= maxHausdorff &&
        (best.is_null() || level["triangles"].get<std::size_t>() < best["triangles"].get<std::size_t>()))
      best = level;
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cubist-mesh-reference: the input mesh, loaded and cleaned as cubist-bake loads it, simplified by "
               "meshoptimizer to 1, 1/2, ... 1/128 of its triangles; each level's size and its Hausdorff and RMS "
               "distance to the mesh (of its bounding-box diagonal), as JSON on stdout. Bytes: " +
               std::string(kBytesRule)};
  std::string meshPath;
  cubist::BakeSettings settings;
  std::optional<double> maxHausdorff;
  std::string writeDir;
  app.add_option("--mesh", meshPath, "input mesh (.obj .ply .off .stl)")->required()->type_name("FILE");
  app.add_flag("--fill-holes", settings.fillHoles, "close the mesh's open boundaries instead of refusing them");
  app.add_flag("--largest-component", settings.largestComponent, "keep only the mesh's largest connected component");
  app.add_flag("--repair", settings.repair, "fix duplicate and degenerate faces, non-manifold edges and vertices");
  app.add_option("--max-hausdorff", maxHausdorff, "also report the smallest level within this distance (of the diagonal)")
      ->type_name("H")
      ->check(CLI::Validator(
          [](std::string& v) {
            char* end = nullptr;
            const double h = std::strtod(v.c_str(), &end);
            return end != v.c_str() && *end == '\0' && h >= 0.0
                       ? std::string()
                       : v + " is not a distance; give a number of 0 or more (a fraction of the diagonal)";
          },
          ""));
  app.add_option("--write-levels", writeDir,
                 "also write M (input.ply) and each level (level-K.ply) as binary PLY into DIR, with DIR/levels.json "
                 "listing each level's file, triangles and Hausdorff distance (in M's units and of its diagonal)")
      ->type_name("DIR");
  app.get_formatter()->column_width(34);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help
    std::fprintf(stderr, "cubist-mesh-reference: error: %s (see --help)\n", error.what());
    return 1;
  }
  try {
    const cubist::MeshStage stage = cubist::loadMeshStage(settings, meshPath);
    const cubist::TriangleMesh& mesh = stage.loaded.mesh;
    const std::vector<MeasuredLevel> levels = measureLevels(mesh);
    nlohmann::ordered_json out = {{"mesh", meshPath},
                                  {"input_vertices", mesh.positions.size()},
                                  {"input_triangles", mesh.triangles.size()},
                                  {"bytes_rule", kBytesRule},
                                  {"levels", levelsJson(levels)}};
    if (maxHausdorff) {
      out["max_hausdorff"] = *maxHausdorff;
      out["smallest_within"] = smallestWithin(out["levels"], *maxHausdorff);
    }
    if (!writeDir.empty()) {
      writeLevels(writeDir, stage, settings, levels);
      out["written"] = (std::filesystem::path(writeDir) / "levels.json").string();
    }
    std::printf("%s\n", out.dump(2).c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cubist-mesh-reference: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
