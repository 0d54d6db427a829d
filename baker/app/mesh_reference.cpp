// cubist-mesh-reference: what a game would ship instead of a Cubist asset. M, loaded and cleaned
// as cubist-bake loads it, simplified by meshoptimizer to a fixed series of triangle counts; each
// level's size as an indexed triangle mesh and its two-sided distance to M, measured as the bake
// measures its own surfaces (common/surface_distance.h). One JSON object on stdout.
#include <meshoptimizer.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cubist/baker/common/surface_distance.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/pipeline/bake_inputs.h"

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

nlohmann::ordered_json measureLevels(const cubist::TriangleMesh& mesh) {
  std::vector<float> positions;
  for (const glm::dvec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) positions.push_back(float(p[k]));
  std::vector<unsigned> indices;
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  const cubist::SurfaceQuery meshQuery(mesh);
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (const double ratio : kRatios) {
    const cubist::TriangleMesh level = simplified(mesh, positions, indices, ratio);
    if (level.triangles.empty()) break;  // nothing left to measure (a mesh of a few triangles)
    const cubist::SurfaceDistance d =
        cubist::measureSurfaceDistance(mesh, meshQuery, level, cubist::DistanceStatistics::largestAndRms);
    levels.push_back({{"ratio", ratio},
                      {"triangles", level.triangles.size()},
                      {"vertices", level.positions.size()},
                      {"bytes", meshBytes(level.positions.size(), level.triangles.size())},
                      {"hausdorff", d.hausdorff},
                      {"mesh_to_reference", d.meshToSurface},
                      {"reference_to_mesh", d.surfaceToMesh},
                      {"rms", d.rms}});
  }
  return levels;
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
  app.add_option("--mesh", meshPath, "input mesh (.obj .ply .off .stl)")->required()->type_name("FILE");
  app.add_flag("--fill-holes", settings.fillHoles, "close the mesh's open boundaries instead of refusing them");
  app.add_flag("--largest-component", settings.largestComponent, "keep only the mesh's largest connected component");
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
    nlohmann::ordered_json out = {{"mesh", meshPath},
                                  {"input_vertices", mesh.positions.size()},
                                  {"input_triangles", mesh.triangles.size()},
                                  {"bytes_rule", kBytesRule},
                                  {"levels", measureLevels(mesh)}};
    if (maxHausdorff) {
      out["max_hausdorff"] = *maxHausdorff;
      out["smallest_within"] = smallestWithin(out["levels"], *maxHausdorff);
    }
    std::printf("%s\n", out.dump(2).c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cubist-mesh-reference: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
