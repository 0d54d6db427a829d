#include "generated_meshes.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "cubist/baker/map/grid_surface.h"

namespace cubist::test {

TriangleMesh torusMesh(double majorRadius, double tubeRadius, int around, int tube) {
  TriangleMesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double u = 2.0 * std::numbers::pi * i / around, v = 2.0 * std::numbers::pi * j / tube;
      const double ring = majorRadius + tubeRadius * std::cos(v);
      m.positions.push_back({ring * std::cos(u), tubeRadius * std::sin(v), ring * std::sin(u)});
    }
  const auto id = [&](int i, int j) { return uint32_t((i % around) * tube + (j % tube)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      // Counter-clockwise seen from outside: u runs toward +z from +x, v outward then up.
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  return m;
}

TriangleMesh roundedPolycubeMesh(const Polycube& polycube, int levels, int smoothingSteps) {
  const PolycubeSurface surface = buildPolycubeSurface(polycube, "generated polycube");
  TriangleMesh m = triangulate(refinePolycubeSurface(polycube, surface, levels).domain);
  std::vector<std::vector<uint32_t>> neighbours(m.positions.size());
  for (const auto& t : m.triangles)
    for (int c = 0; c < 3; ++c) {
      auto& n = neighbours[t[c]];
      for (uint32_t other : {t[(c + 1) % 3], t[(c + 2) % 3]})
        if (std::find(n.begin(), n.end(), other) == n.end()) n.push_back(other);
    }
  // Taubin's lambda|mu smoothing: rounds the corners without shrinking the shape much.
  for (int step = 0; step < 2 * smoothingSteps; ++step) {
    const double factor = step % 2 == 0 ? 0.5 : -0.53;
    std::vector<glm::dvec3> next = m.positions;
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      glm::dvec3 mean(0.0);
      for (uint32_t n : neighbours[v]) mean += m.positions[n];
      mean /= double(neighbours[v].size());
      next[v] = m.positions[v] + factor * (mean - m.positions[v]);
    }
    m.positions = std::move(next);
  }
  return m;
}

std::string slabWithHolesJson(int holes, int depth, double cellSize, const glm::dvec3& origin, int baseSplit) {
  std::ostringstream out;
  out << "{\"format\": \"cubist-polycube\", \"version\": 1, \"base_split\": " << baseSplit << ", \"cell_size\": " << cellSize << ", \"origin\": ["
      << origin.x << ", " << origin.y << ", " << origin.z << "], \"cells\": [";
  bool first = true;
  for (int i = 0; i < 2 * holes + 1; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < depth; ++k) {
        if (i % 2 == 1 && j == 1) continue;
        out << (first ? "" : ", ") << "[" << i << "," << j << "," << k << "]";
        first = false;
      }
  out << "]}";
  return out.str();
}

std::string slabWithHoleCellsJson(int width, int height, int depth, double cellSize, const std::vector<glm::ivec2>& holes,
                                  int baseSplit) {
  std::ostringstream out;
  out << "{\"format\": \"cubist-polycube\", \"version\": 1, \"base_split\": " << baseSplit
      << ", \"cell_size\": " << cellSize << ", \"origin\": [0, 0, 0], \"cells\": [";
  bool first = true;
  for (int i = 0; i < width; ++i)
    for (int j = 0; j < height; ++j) {
      if (std::find(holes.begin(), holes.end(), glm::ivec2(i, j)) != holes.end()) continue;
      for (int k = 0; k < depth; ++k) {
        out << (first ? "" : ", ") << "[" << i << "," << j << "," << k << "]";
        first = false;
      }
    }
  out << "]}";
  return out.str();
}

std::vector<glm::ivec2> gridOfHoles(int& size) {
  size = 5;
  return {{1, 1}, {3, 1}, {1, 3}, {3, 3}};
}

std::vector<glm::ivec2> ringOfHoles(int count, int& size) {
  // Around the slab's centre, two cells apart; pairs at the same x are side by side.
  const std::vector<glm::ivec2> six{{1, 2}, {3, 1}, {5, 2}, {5, 4}, {3, 5}, {1, 4}};
  const std::vector<glm::ivec2> eight{{1, 3}, {3, 1}, {5, 1}, {7, 3}, {7, 5}, {5, 7}, {3, 7}, {1, 5}};
  size = count <= 6 ? 7 : 9;
  const std::vector<glm::ivec2>& ring = count <= 6 ? six : eight;
  return {ring.begin(), ring.begin() + std::min<std::size_t>(std::size_t(count), ring.size())};
}

std::vector<glm::ivec2> holesOfGenus(int genus, int& width, int& height) {
  if (genus <= 3) {
    width = 2 * genus + 1;
    height = 3;
    std::vector<glm::ivec2> row;
    for (int h = 0; h < genus; ++h) row.push_back({2 * h + 1, 1});
    return row;
  }
  const std::vector<glm::ivec2> holes = genus == 4 ? gridOfHoles(width) : ringOfHoles(genus, width);
  height = width;
  return holes;
}

std::string controlPointsJson(const glm::dvec3& meshFirst, const glm::dvec3& polycubeFirst,
                              const glm::dvec3& meshSecond, const glm::dvec3& polycubeSecond) {
  std::ostringstream out;
  out.precision(17);
  const auto point = [&](const glm::dvec3& p) {
    std::ostringstream s;
    s.precision(17);
    s << "[" << p.x << ", " << p.y << ", " << p.z << "]";
    return s.str();
  };
  out << "{\"format\": \"cubist-strokes\", \"version\": 1, \"control_points\": [{\"mesh\": " << point(meshFirst)
      << ", \"polycube\": " << point(polycubeFirst) << "}, {\"mesh\": " << point(meshSecond)
      << ", \"polycube\": " << point(polycubeSecond) << "}], \"strokes\": []}";
  return out.str();
}

void writeOff(const std::string& path, const TriangleMesh& mesh) {
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << mesh.positions.size() << " " << mesh.triangles.size() << " 0\n";
  for (const auto& p : mesh.positions) out << p.x << " " << p.y << " " << p.z << "\n";
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

}  // namespace cubist::test
