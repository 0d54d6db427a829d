// --repair (mesh_repair.h) on small meshes built with one defect each: the repaired mesh must
// be a closed, edge- and vertex-manifold, consistently oriented surface, and the report must
// count exactly what changed; without --repair the loader refuses, naming the defect and
// suggesting --repair. And the corpus's beast, refused today for its two non-manifold edges.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cubist/baker/input/hole_filling.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/input/mesh_repair.h"
#include "cubist/engine/error.h"
#include "mesh_checks.h"

namespace fs = std::filesystem;
using cubist::LoadedMesh;
using cubist::loadMesh;
using cubist::MeshLoadOptions;
using cubist::MeshRepairReport;
using cubist::TriangleMesh;
using cubist::test::expectClosedManifold;
using cubist::test::signedVolume;

namespace {

fs::path writeText(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / "mesh_repair";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

std::string loadError(const fs::path& path, const MeshLoadOptions& options = {}) {
  try {
    loadMesh(path, options);
  } catch (const cubist::InputError& error) {
    return error.what();
  }
  return "";
}

struct Soup {
  std::vector<glm::dvec3> positions;
  std::vector<std::array<int, 3>> faces;
  std::string off() const {
    std::string text = "OFF\n" + std::to_string(positions.size()) + " " + std::to_string(faces.size()) + " 0\n";
    for (const glm::dvec3& p : positions) {
      char line[96];
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
      text += line;
    }
    for (const auto& f : faces)
      text += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    return text;
  }
};

// The octahedron with vertices +X -X +Y -Y +Z -Z (0..5), wound outwards.
Soup octahedron() {
  Soup s;
  s.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int sx : {1, -1})
    for (int sy : {1, -1})
      for (int sz : {1, -1}) {
        const int x = sx > 0 ? 0 : 1, y = sy > 0 ? 2 : 3, z = sz > 0 ? 4 : 5;
        if (sx * sy * sz > 0) s.faces.push_back({x, y, z});
        else s.faces.push_back({x, z, y});
      }
  return s;
}

// A latitude-longitude sphere of radius r about c: 2 * n * (n - 1) triangles.
void addSphere(Soup& s, glm::dvec3 c, double r, int n) {
  const int base = static_cast<int>(s.positions.size());
  s.positions.push_back(c + glm::dvec3(0, 0, r));
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double theta = std::numbers::pi * i / n, phi = 2 * std::numbers::pi * j / n;
      s.positions.push_back(c + r * glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  s.positions.push_back(c - glm::dvec3(0, 0, r));
  const int south = static_cast<int>(s.positions.size()) - 1;
  auto ring = [&](int i, int j) { return base + 1 + (i - 1) * n + (j % n); };
  for (int j = 0; j < n; ++j) {
    s.faces.push_back({base, ring(1, j), ring(1, j + 1)});
    s.faces.push_back({south, ring(n - 1, j + 1), ring(n - 1, j)});
    for (int i = 1; i + 1 < n; ++i) {
      s.faces.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      s.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
}

// Every count of the report but the ones named is zero.
void expectOnly(const MeshRepairReport& r, const std::map<std::string, std::size_t>& counts) {
  nlohmann::json j = r;
  for (const auto& [key, value] : j.items()) {
    const auto wanted = counts.find(key);
    EXPECT_EQ(value.get<std::size_t>(), wanted == counts.end() ? 0 : wanted->second) << key;
  }
  for (const auto& [key, value] : counts) EXPECT_TRUE(j.contains(key)) << key;
}

}  // namespace

TEST(MeshRepair, ACopiedFaceIsRemovedOnce) {
  Soup s = octahedron();
  s.faces.push_back(s.faces[3]);
  const fs::path path = writeText("copied-face.off", s.off());
  const std::string refused = loadError(path);
  EXPECT_NE(refused.find("copied-face.off' is not edge-manifold: 3 edge(s)"), std::string::npos) << refused;
  EXPECT_NE(refused.find("use --repair to fix it (here: 1 duplicate face removed)"), std::string::npos) << refused;

  const LoadedMesh loaded = loadMesh(path, {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.mesh.triangles.size(), 8u);
  EXPECT_NEAR(signedVolume(loaded.mesh), 4.0 / 3.0, 1e-12);
  EXPECT_TRUE(loaded.report.repaired);
  expectOnly(loaded.report.repair, {{"duplicate_faces_removed", 1}});
}

// As in the corpus's beast: two quads that share three corners in opposite order, so their
// triangles on those corners cancel (a fin folded flat onto itself, its tip a self-touching fan).
TEST(MeshRepair, AFoldedFinCancelsOut) {
  Soup s = octahedron();
  s.positions.push_back({0.6, 0.6, 0.0});  // 6: the fin's tip, beside edge +X +Y
  s.faces.push_back({0, 6, 2});
  s.faces.push_back({2, 6, 0});
  const fs::path path = writeText("folded-fin.off", s.off());
  const std::string refused = loadError(path);
  EXPECT_NE(refused.find("folded-fin.off' is not edge-manifold: 1 edge(s) have more than two faces; the first joins "
                         "vertex 0 at (1, 0, 0) and vertex 2 (4 faces)"),
            std::string::npos)
      << refused;
  EXPECT_NE(refused.find("--repair"), std::string::npos) << refused;
  EXPECT_NE(refused.find("2 duplicate faces removed"), std::string::npos) << refused;

  const LoadedMesh loaded = loadMesh(path, {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.mesh.triangles.size(), 8u);
  EXPECT_EQ(loaded.mesh.positions.size(), 6u);
  EXPECT_EQ(loaded.report.unreferencedVerticesDropped, 1u);  // the tip
  expectOnly(loaded.report.repair, {{"duplicate_faces_removed", 2}});
}

// A cap: vertex 6 on the middle of edge +X +Y splits the face on one side of it, and a
// zero-area triangle (+X, +Y, 6) closes the sliver. Dropping it (what the loader does alone)
// opens a hole; the repair flips its long edge instead.
TEST(MeshRepair, ACapIsFlippedAway) {
  Soup s = octahedron();
  s.positions.push_back({0.5, 0.5, 0.0});
  for (auto& f : s.faces)
    if (f == std::array{0, 2, 4}) f = {0, 6, 4};
  s.faces.push_back({6, 2, 4});
  s.faces.push_back({0, 2, 6});  // the cap
  const fs::path path = writeText("cap.off", s.off());
  const std::string refused = loadError(path);
  EXPECT_NE(refused.find("cap.off' is not closed: 1 boundary loop(s) with 3 edges"), std::string::npos) << refused;

  const LoadedMesh loaded = loadMesh(path, {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.mesh.triangles.size(), 10u);
  EXPECT_EQ(loaded.report.degenerateFacesDropped, 0u);
  EXPECT_NEAR(signedVolume(loaded.mesh), 4.0 / 3.0, 1e-12);
  for (const auto& t : loaded.mesh.triangles) {
    const auto& p = loaded.mesh.positions;
    EXPECT_GT(glm::length(glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]])), 0.1);
  }
  expectOnly(loaded.report.repair, {{"caps_flipped", 1}});
}

// A needle: vertex 6 on edge +X +Y, 2^-22 (exact in the reader's floats, so the triangle's
// area is exactly zero) away from +X; the zero-area triangle's tiny edge is collapsed (6
// welded onto +X), leaving the octahedron.
TEST(MeshRepair, ANeedleIsCollapsed) {
  Soup s = octahedron();
  s.positions.push_back(glm::dvec3(1, 0, 0) + std::ldexp(1.0, -22) * glm::dvec3(-1, 1, 0));
  for (auto& f : s.faces)
    if (f == std::array{0, 2, 4}) f = {0, 6, 4};
  s.faces.push_back({6, 2, 4});
  s.faces.push_back({0, 2, 6});  // the needle
  const LoadedMesh loaded = loadMesh(writeText("needle.off", s.off()), {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.mesh.triangles.size(), 8u);
  EXPECT_EQ(loaded.mesh.positions.size(), 6u);
  EXPECT_NEAR(signedVolume(loaded.mesh), 4.0 / 3.0, 1e-12);
  expectOnly(loaded.report.repair, {{"needles_collapsed", 1}});
}

// A fin: a third triangle on an edge of a closed tetrahedron has no partner and goes.
TEST(MeshRepair, AFinOnAnEdgeIsRemoved) {
  const std::string off = "OFF\n5 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 1 2 4\n";
  const fs::path path = writeText("fin.off", off);
  const std::string refused = loadError(path);
  EXPECT_NE(refused.find("fin.off' is not edge-manifold"), std::string::npos) << refused;
  EXPECT_NE(refused.find("(here: 1 non-manifold edge split, 1 unpaired face on such an edge removed)"),
            std::string::npos)
      << refused;
  const LoadedMesh loaded = loadMesh(path, {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.mesh.triangles.size(), 4u);
  EXPECT_NEAR(signedVolume(loaded.mesh), 1.0 / 6.0, 1e-12);
  expectOnly(loaded.report.repair, {{"non_manifold_edges", 1}, {"unpaired_faces_removed", 1}});
}

// Two tetrahedra that share an edge (four triangles on it): paired by the wedges of solid
// about the edge, they come apart as two closed tetrahedra (pairing across the empty wedges
// would instead make one pinched surface of eight triangles).
TEST(MeshRepair, SolidsSharingAnEdgeComeApart) {
  const std::string off =
      "OFF\n6 8 0\n0 0 0\n0 0 1\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n"
      "3 0 1 3\n3 0 2 1\n3 0 3 2\n3 1 2 3\n"    // the tetrahedron on +x +y
      "3 0 1 5\n3 0 4 1\n3 0 5 4\n3 1 4 5\n";  // the one on -x -y
  const fs::path path = writeText("edge-twins.off", off);
  const std::string repairedOnly = loadError(path, {.repair = true});
  EXPECT_NE(repairedOnly.find("edge-twins.off' has 2 connected components (the largest has 4 of 8 triangles); use "
                              "--largest-component"),
            std::string::npos)
      << repairedOnly;
  const LoadedMesh loaded = loadMesh(path, {.largestComponent = true, .repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.mesh.triangles.size(), 4u);
  EXPECT_EQ(loaded.report.componentsDropped, 1u);
  EXPECT_NEAR(signedVolume(loaded.mesh), 1.0 / 6.0, 1e-12);
  expectOnly(loaded.report.repair, {{"non_manifold_edges", 1}, {"non_manifold_vertices", 2}, {"vertices_added", 2}});
}

// A torus whose one meridian ring is shrunk to a point: one component whose surface touches
// itself at that vertex (two fans). Split there, it is a sphere.
TEST(MeshRepair, APinchedTorusBecomesASphere) {
  constexpr int rings = 12, around = 8;
  Soup s;
  s.positions.push_back({2, 0, 0});  // 0: ring 0, shrunk to the core circle's point
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < around; ++j) {
      const double u = 2 * std::numbers::pi * i / rings, v = 2 * std::numbers::pi * j / around;
      const double r = 2 + 0.5 * std::cos(v);
      s.positions.push_back({r * std::cos(u), r * std::sin(u), 0.5 * std::sin(v)});
    }
  auto at = [&](int i, int j) { return (i % rings) == 0 ? 0 : 1 + ((i % rings) - 1) * around + (j % around); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < around; ++j) {
      const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (a != b && b != c && c != a) s.faces.push_back({a, b, c});
      if (a != c && c != d && d != a) s.faces.push_back({a, c, d});
    }
  const fs::path path = writeText("pinched-torus.off", s.off());
  const std::string refused = loadError(path);
  EXPECT_NE(refused.find("pinched-torus.off' is not vertex-manifold: 1 vertex(es) join separate fans"),
            std::string::npos)
      << refused;
  EXPECT_NE(refused.find("the first is vertex 0 at (2, 0, 0); use --repair to fix it (here: 1 non-manifold vertex split)"),
            std::string::npos)
      << refused;
  const LoadedMesh loaded = loadMesh(path, {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.report.genus, 0);
  EXPECT_EQ(loaded.mesh.positions.size(), s.positions.size() + 1);
  EXPECT_EQ(loaded.mesh.positions.back(), glm::dvec3(2, 0, 0));  // the copy, where the vertex was
  expectOnly(loaded.report.repair, {{"non_manifold_vertices", 1}, {"vertices_added", 1}});
}

// A sphere of 760 triangles and, beside it, a stray tetrahedron (4 < 1% of 760): the stray goes.
TEST(MeshRepair, TinyComponentsAreRemoved) {
  Soup s;
  addSphere(s, {0, 0, 0}, 1.0, 20);
  const int t = static_cast<int>(s.positions.size());
  for (const glm::dvec3& p : {glm::dvec3(3, 0, 0), glm::dvec3(3.1, 0, 0), glm::dvec3(3, 0.1, 0), glm::dvec3(3, 0, 0.1)})
    s.positions.push_back(p);
  for (const auto& f : {std::array{0, 2, 1}, std::array{0, 1, 3}, std::array{0, 3, 2}, std::array{1, 2, 3}})
    s.faces.push_back({t + f[0], t + f[1], t + f[2]});
  const fs::path path = writeText("stray.off", s.off());
  const std::string refused = loadError(path);
  EXPECT_NE(refused.find("stray.off' has 2 connected components (the largest has 760 of 764 triangles); use --repair "
                         "to drop the tiny ones, --largest-component"),
            std::string::npos)
      << refused;
  const LoadedMesh loaded = loadMesh(path, {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.mesh.triangles.size(), 760u);
  EXPECT_EQ(loaded.report.componentsDropped, 0u);
  expectOnly(loaded.report.repair, {{"tiny_components_removed", 1}, {"tiny_component_triangles_removed", 4}});
}

TEST(MeshRepair, ACleanMeshIsLeftAsItIs) {
  Soup s;
  addSphere(s, {0, 0, 0}, 1.0, 12);
  const fs::path path = writeText("clean.off", s.off());
  const LoadedMesh plain = loadMesh(path), repaired = loadMesh(path, {.repair = true});
  EXPECT_EQ(plain.mesh.positions, repaired.mesh.positions);
  EXPECT_EQ(plain.mesh.triangles, repaired.mesh.triangles);
  expectOnly(repaired.report.repair, {});
  EXPECT_EQ(cubist::describeRepair(repaired.report.repair), "nothing changed");
}

// ../shared/corpus/beast.obj (not part of the project): refused for two non-manifold edges,
// each where two quads share three corners in opposite order; --repair removes the four
// cancelling triangles and leaves a closed genus-0 surface.
TEST(MeshRepair, CorpusBeastIsRepaired) {
  const fs::path beast = fs::path(CUBIST_SOURCE_DIR) / ".." / "shared" / "corpus" / "beast.obj";
  if (!fs::exists(beast)) GTEST_SKIP() << beast << " is not there (the shared corpus is optional)";
  const std::string refused = loadError(beast);
  EXPECT_NE(refused.find("is not edge-manifold: 2 edge(s)"), std::string::npos) << refused;
  EXPECT_NE(refused.find("use --repair to fix it (here: 4 duplicate faces removed)"), std::string::npos) << refused;
  const LoadedMesh loaded = loadMesh(beast, {.repair = true});
  expectClosedManifold(loaded.mesh);
  EXPECT_EQ(loaded.report.genus, 0);
  EXPECT_EQ(loaded.report.unreferencedVerticesDropped, 2u);
  expectOnly(loaded.report.repair, {{"duplicate_faces_removed", 4}});
}
