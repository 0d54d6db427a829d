// loadMesh on real meshes and on small broken files written by the tests themselves:
// every check must fire with a message that says what and where, and every repair must
// be counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "cubist/baker/input/hole_filling.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/engine/error.h"
#include "mesh_checks.h"

namespace fs = std::filesystem;
using cubist::InputError;
using cubist::loadMesh;
using cubist::LoadedMesh;
using cubist::loadPaintedSurface;
using cubist::MeshLoadOptions;
using cubist::PaintedSurface;
using cubist::TriangleMesh;
using cubist::test::expectClosedOriented;
using cubist::test::signedVolume;

namespace {

fs::path meshPath(const std::string& name) { return fs::path(CUBIST_CONTENT_DIR) / "meshes" / name; }

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / "mesh_input";
  fs::create_directories(dir);
  return dir / name;
}

fs::path writeText(const std::string& name, const std::string& text) {
  const fs::path path = scratch(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

template <typename T>
void appendBytes(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// The message of the InputError that loading `path` throws ("" if none is thrown).
std::string loadError(const fs::path& path, const MeshLoadOptions& options = {}) {
  try {
    loadMesh(path, options);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

double area(const TriangleMesh& mesh) {
  double sum = 0.0;
  for (const auto& t : mesh.triangles)
    sum += 0.5 * glm::length(glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]));
  return sum;
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double pointTriangleDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(ap);
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  const double denom = 1.0 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

const char* kTetraVertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
const char* kTetraFaces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";  // outward

std::string tetraOff() { return std::string("OFF\n4 4 0\n") + kTetraVertices + kTetraFaces; }

// Painted weights (a morph target's per-texel weights): vertex colours as the mean of red,
// green and blue, from each format a paint program exports.
TEST(PaintedSurface, VertexColoursOfPlyOffAndObjBecomeWeights) {
  const std::string ply = std::string("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                      "element face 4\nproperty list uchar int vertex_indices\nend_header\n") +
                          "0 0 0 0 0 0\n1 0 0 255 255 255\n0 1 0 255 0 0\n0 0 1 51 102 153\n" + kTetraFaces;
  const std::string off = std::string("COFF\n4 4 0\n0 0 0 0 0 0 255\n1 0 0 255 255 255 255\n0 1 0 255 0 0 255\n"
                                      "0 0 1 51 102 153 255\n") + kTetraFaces;
  const std::string obj = "v 0 0 0 0 0 0\nv 1 0 0 1 1 1\nv 0 1 0 1 0 0\nv 0 0 1 0.2 0.4 0.6\n"
                          "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  for (const auto& [name, text] : {std::pair{"painted.ply", ply}, std::pair{"painted.off", off}, std::pair{"painted.obj", obj}}) {
    SCOPED_TRACE(name);
    const PaintedSurface painted = loadPaintedSurface(writeText(name, text));
    ASSERT_EQ(painted.mesh.positions.size(), 4u);
    EXPECT_EQ(painted.mesh.triangles.size(), 4u);
    ASSERT_EQ(painted.weights.size(), 4u);
    EXPECT_NEAR(painted.weights[0], 0.0f, 1e-6f);
    EXPECT_NEAR(painted.weights[1], 1.0f, 1e-6f);
    EXPECT_NEAR(painted.weights[2], 1.0f / 3.0f, 1e-6f);
    EXPECT_NEAR(painted.weights[3], 0.4f, 1e-6f);
  }
}

TEST(PaintedSurface, AMeshWithoutColoursIsRefused) {
  const fs::path plain = writeText("plain.off", std::string("OFF\n4 4 0\n") + kTetraVertices + kTetraFaces);
  try {
    (void)loadPaintedSurface(plain);
    FAIL() << "a mesh without vertex colours was accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("plain.off"), std::string::npos) << message;
    EXPECT_NE(message.find("vertex 0 has no colour"), std::string::npos) << message;
  }
}

}  // namespace

// ---- real meshes -------------------------------------------------------------

TEST(MeshInput, BunnySmallLoadsUnchanged) {
  const LoadedMesh loaded = loadMesh(meshPath("bunny-small.off"));
  EXPECT_EQ(loaded.report.inputVertices, 3485u);
  EXPECT_EQ(loaded.report.inputFaces, 6966u);
  EXPECT_EQ(loaded.mesh.positions.size(), 3485u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 6966u);
  EXPECT_EQ(loaded.report.polygonsTriangulated + loaded.report.degenerateFacesDropped +
                loaded.report.unreferencedVerticesDropped + loaded.report.componentsDropped + loaded.report.holesFilled,
            0u);
  EXPECT_EQ(loaded.report.genus, 0);
  expectClosedOriented(loaded.mesh);
  EXPECT_GT(signedVolume(loaded.mesh), 0.0);
}

TEST(MeshInput, KnightLoads) {
  const LoadedMesh loaded = loadMesh(meshPath("knight-small.off"));
  EXPECT_EQ(loaded.mesh.positions.size(), 502u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 1000u);
  EXPECT_EQ(loaded.report.genus, 0);
  expectClosedOriented(loaded.mesh);
  EXPECT_GT(signedVolume(loaded.mesh), 0.0);
}

TEST(MeshInput, ThreeHolesHasGenusThree) {
  const LoadedMesh loaded = loadMesh(meshPath("3holes.off"));
  EXPECT_EQ(loaded.mesh.triangles.size(), 7200u);
  EXPECT_EQ(loaded.report.genus, 3);
  expectClosedOriented(loaded.mesh);
}

TEST(MeshInput, StanfordBunnyRefusesHolesWithoutFilling) {
  const std::string message = loadError(meshPath("stanford-bunny.obj"));
  EXPECT_NE(message.find("stanford-bunny.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("5 boundary loop"), std::string::npos) << message;
  EXPECT_NE(message.find("--fill-holes"), std::string::npos) << message;
}

TEST(MeshInput, StanfordBunnyHolesAreFilled) {
  const LoadedMesh original = [] {
    // The same scan without filling, for distances: hole filling must not move old vertices.
    MeshLoadOptions options;
    options.fillHoles = true;
    const auto start = std::chrono::steady_clock::now();
    LoadedMesh result = loadMesh(meshPath("stanford-bunny.obj"), options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("stanford-bunny.obj: load + checks + fill %.3f s; %zu degenerate faces dropped, %zu fill triangles\n",
                seconds, result.report.degenerateFacesDropped, result.report.holeTrianglesAdded);
    return result;
  }();
  const cubist::MeshLoadReport& report = original.report;
  EXPECT_EQ(report.inputVertices, 35947u);
  EXPECT_EQ(report.inputFaces, 69451u);
  EXPECT_EQ(report.unreferencedVerticesDropped, 1113u);
  EXPECT_EQ(report.holesFilled, 5u);
  EXPECT_EQ(report.holesInflated, 0u);  // faired patches off the scan stay as they are
  EXPECT_EQ(report.genus, 0);
  const TriangleMesh& mesh = original.mesh;
  expectClosedOriented(mesh);
  EXPECT_GT(signedVolume(mesh), 0.0);

  const std::size_t keptVertices = 35947 - 1113;
  const std::size_t keptTriangles = 69451 - report.degenerateFacesDropped;
  ASSERT_EQ(mesh.triangles.size(), keptTriangles + report.holeTrianglesAdded);
  ASSERT_GT(mesh.positions.size(), keptVertices) << "refinement added no vertex";

  // Fill edges have the density of the scan.
  double meshEdge = 0.0, fillEdge = 0.0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      const double length = glm::length(mesh.positions[mesh.triangles[f][c]] - mesh.positions[mesh.triangles[f][(c + 1) % 3]]);
      (f < keptTriangles ? meshEdge : fillEdge) += length;
    }
  meshEdge /= 3.0 * static_cast<double>(keptTriangles);
  fillEdge /= 3.0 * static_cast<double>(report.holeTrianglesAdded);
  std::printf("mean edge length: fill %.3g, scan %.3g\n", fillEdge, meshEdge);
  EXPECT_GT(fillEdge, 0.6 * meshEdge);
  EXPECT_LT(fillEdge, 1.6 * meshEdge);

  // The faired patch is smooth: neighbouring fill triangles never fold sharply.
  std::map<std::pair<uint32_t, uint32_t>, std::vector<glm::dvec3>> fillNormals;
  for (std::size_t f = keptTriangles; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const glm::dvec3 normal = glm::normalize(
        glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]));
    for (int c = 0; c < 3; ++c) fillNormals[{std::min(t[c], t[(c + 1) % 3]), std::max(t[c], t[(c + 1) % 3])}].push_back(normal);
  }
  double sharpest = 0.0;
  for (const auto& [edge, normals] : fillNormals)
    if (normals.size() == 2) sharpest = std::max(sharpest, std::acos(std::clamp(glm::dot(normals[0], normals[1]), -1.0, 1.0)));
  EXPECT_LT(sharpest * 180.0 / std::numbers::pi, 70.0);

  // New vertices stay close to the scan: none farther from the nearest scan vertex than a
  // small fraction of the diagonal (the largest hole, in the base, is about 4% across).
  const double diagonal = cubist::boundingBox(mesh.positions).diagonal();
  double worst = 0.0;
  for (std::size_t v = keptVertices; v < mesh.positions.size(); ++v) {
    double nearest = std::numeric_limits<double>::max();
    for (std::size_t w = 0; w < keptVertices; ++w)
      nearest = std::min(nearest, glm::length(mesh.positions[v] - mesh.positions[w]));
    worst = std::max(worst, nearest);
  }
  std::printf("farthest new vertex: %.4f of the diagonal\n", worst / diagonal);
  EXPECT_LT(worst, 0.05 * diagonal);
}

// ---- reading ---------------------------------------------------------------------

TEST(MeshInput, MissingFileUnknownExtensionEmptyAndDamaged) {
  std::string message = loadError(scratch("does-not-exist.obj"));
  EXPECT_NE(message.find("does-not-exist.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("no such file"), std::string::npos) << message;

  message = loadError(writeText("tetra.xyz", tetraOff()));
  EXPECT_NE(message.find("unknown extension '.xyz'"), std::string::npos) << message;

  message = loadError(writeText("points.off", std::string("OFF\n4 0 0\n") + kTetraVertices));
  EXPECT_NE(message.find("points.off' has no faces (4 vertices"), std::string::npos) << message;

  message = loadError(writeText("damaged.ply", "this is not a mesh\n"));
  EXPECT_NE(message.find("cannot read mesh '"), std::string::npos) << message;
  EXPECT_NE(message.find("damaged.ply': the file is damaged or not a valid ply file"), std::string::npos) << message;

  message = loadError(writeText("truncated.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"));
  EXPECT_FALSE(message.empty()) << "a truncated file must not load";

  message = loadError(writeText("bad-index.off", std::string("OFF\n4 4 0\n") + kTetraVertices +
                                                     "3 0 2 1\n3 0 1 3\n3 0 3 9\n3 1 2 3\n"));
  EXPECT_NE(message.find("face 2 uses vertex index 9 but the file has 4 vertices"), std::string::npos) << message;
}

TEST(MeshInput, NonFiniteCoordinateNamesVertexAndValue) {
  // Text readers refuse "nan" themselves; a binary PLY carries it through.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float coordinates[12] = {0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1};
  for (float c : coordinates) appendBytes(ply, c);
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& face : faces) {
    appendBytes(ply, uint8_t{3});
    for (int v : face) appendBytes(ply, int32_t{v});
  }
  const std::string message = loadError(writeText("nan.ply", ply));
  EXPECT_NE(message.find("nan.ply' has a non-finite coordinate at vertex 2 (y = nan)"), std::string::npos) << message;
}

TEST(MeshInput, NonFiniteObjCoordinateNamesVertexAndLine) {
  const std::string obj = "v 0 0 0\nv 1 0 0\n# comment\nv 0 inf 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const std::string message = loadError(writeText("inf.obj", obj));
  EXPECT_NE(message.find("inf.obj' has a non-finite coordinate at vertex 2 (y = inf, line 4)"), std::string::npos)
      << message;
}

TEST(MeshInput, BinaryPlyTetrahedronLoads) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (double c : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) appendBytes(ply, c);
  for (const auto& face : {std::array{0, 2, 1}, std::array{0, 1, 3}, std::array{0, 3, 2}, std::array{1, 2, 3}}) {
    appendBytes(ply, uint8_t{3});
    for (int v : face) appendBytes(ply, int32_t{v});
  }
  const LoadedMesh loaded = loadMesh(writeText("tetra.ply", ply));
  EXPECT_EQ(loaded.mesh.triangles.size(), 4u);
  EXPECT_NEAR(signedVolume(loaded.mesh), 1.0 / 6.0, 1e-12);
}

TEST(MeshInput, StlIsWeldedAsciiAndBinary) {
  const glm::dvec3 p[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string ascii = "solid tetra\n";
  std::string binary(80, ' ');
  appendBytes(binary, uint32_t{4});
  for (const auto& face : faces) {
    ascii += "facet normal 0 0 0\nouter loop\n";
    for (int i = 0; i < 3; ++i) appendBytes(binary, 0.0f);
    for (int v : face) {
      ascii += "vertex " + std::to_string(p[v].x) + " " + std::to_string(p[v].y) + " " + std::to_string(p[v].z) + "\n";
      for (int axis = 0; axis < 3; ++axis) appendBytes(binary, static_cast<float>(p[v][axis]));
    }
    ascii += "endloop\nendfacet\n";
    appendBytes(binary, uint16_t{0});
  }
  ascii += "endsolid tetra\n";
  for (const auto& [name, text] : {std::pair{"ascii.stl", ascii}, std::pair{"binary.stl", binary}}) {
    const LoadedMesh loaded = loadMesh(writeText(name, text));
    EXPECT_EQ(loaded.report.inputVertices, 4u) << name << ": corners are welded by position";
    EXPECT_EQ(loaded.mesh.triangles.size(), 4u) << name;
    EXPECT_EQ(loaded.report.genus, 0) << name;
    expectClosedOriented(loaded.mesh);
  }
}

// ---- repairs -------------------------------------------------------------------

TEST(MeshInput, QuadObjIsTriangulatedAndCounted) {
  const std::string cube =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  const LoadedMesh loaded = loadMesh(writeText("cube.obj", cube));
  EXPECT_EQ(loaded.report.inputFaces, 6u);
  EXPECT_EQ(loaded.report.polygonsTriangulated, 6u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 12u);
  EXPECT_EQ(loaded.report.genus, 0);
  expectClosedOriented(loaded.mesh);
  EXPECT_NEAR(signedVolume(loaded.mesh), 1.0, 1e-12);
}

TEST(MeshInput, ConcavePolygonsAreEarClipped) {
  // An L-shaped prism: the two L caps are concave hexagons whose fan from the first
  // corner would leave the polygon; ear clipping keeps the area exact.
  const double l[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  std::string obj;
  for (double z : {0.0, 1.0})
    for (const auto& q : l) obj += "v " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(z) + "\n";
  // Start the bottom cap at the reflex corner (index 4, 1-based) so a fan would fail.
  obj += "f 4 3 2 1 6 5\nf 10 11 12 7 8 9\n";
  for (int i = 0; i < 6; ++i) {
    const int a = i + 1, b = (i + 1) % 6 + 1;
    obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + 6) + " " + std::to_string(a + 6) + "\n";
  }
  const LoadedMesh loaded = loadMesh(writeText("l-prism.obj", obj));
  EXPECT_EQ(loaded.report.polygonsTriangulated, 8u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 4u + 4u + 12u);
  expectClosedOriented(loaded.mesh);
  EXPECT_NEAR(area(loaded.mesh), 2 * 3.0 + 8.0, 1e-9);
  EXPECT_NEAR(signedVolume(loaded.mesh), 3.0, 1e-9);
}

TEST(MeshInput, DegenerateAndUnreferencedAreDroppedAndCounted) {
  // A tetrahedron plus a face with a repeated corner, a zero-area face through the
  // midpoint (vertex 4) of an edge, and a vertex (5) no face uses.
  const std::string off = std::string("OFF\n6 6 0\n") + kTetraVertices + "0.5 0 0\n7 7 7\n" + kTetraFaces +
                          "3 0 0 1\n3 0 1 4\n";
  const LoadedMesh loaded = loadMesh(writeText("degenerate.off", off));
  EXPECT_EQ(loaded.report.inputFaces, 6u);
  EXPECT_EQ(loaded.report.degenerateFacesDropped, 2u);
  EXPECT_EQ(loaded.report.unreferencedVerticesDropped, 2u);
  EXPECT_EQ(loaded.mesh.positions.size(), 4u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 4u);
  expectClosedOriented(loaded.mesh);
}

TEST(MeshInput, InwardClosedMeshIsFlipped) {
  const std::string off = std::string("OFF\n4 4 0\n") + kTetraVertices + "3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";
  const LoadedMesh loaded = loadMesh(writeText("inward.off", off));
  EXPECT_NEAR(signedVolume(loaded.mesh), 1.0 / 6.0, 1e-12);
}

TEST(MeshInput, InconsistentOrientationIsMadeConsistent) {
  // One face of the cube's twelve triangles flipped: the majority wins.
  const std::string off = std::string("OFF\n4 4 0\n") + kTetraVertices + "3 0 2 1\n3 0 3 1\n3 0 3 2\n3 1 2 3\n";
  const LoadedMesh loaded = loadMesh(writeText("mixed.off", off));
  expectClosedOriented(loaded.mesh);
  EXPECT_NEAR(signedVolume(loaded.mesh), 1.0 / 6.0, 1e-12);
}

// ---- refusals --------------------------------------------------------------------

TEST(MeshInput, NonManifoldEdgeNamesFirstVertex) {
  // A fin: a third face on edge 1-2 of the tetrahedron.
  const std::string off = std::string("OFF\n5 5 0\n") + kTetraVertices + "1 1 1\n" + kTetraFaces + "3 1 2 4\n";
  const std::string message = loadError(writeText("fin.off", off));
  EXPECT_NE(message.find("fin.off' is not edge-manifold: 1 edge(s)"), std::string::npos) << message;
  EXPECT_NE(message.find("joins vertex 1 at (1, 0, 0) and vertex 2 (3 faces)"), std::string::npos) << message;
}

TEST(MeshInput, NonManifoldVertexNamesItInFileNumbering) {
  // Two tetrahedra touching at one vertex (file index 4; vertex 0 is unused, so the
  // cleaned mesh numbers it 3: the message must still say 4).
  const std::string off =
      "OFF\n8 8 0\n9 9 9\n1 0 0\n0 1 0\n0 0 1\n0 0 0\n-1 0 0\n0 -1 0\n0 0 -1\n"
      "3 4 2 1\n3 4 1 3\n3 4 3 2\n3 1 2 3\n"
      "3 4 5 6\n3 4 7 5\n3 4 6 7\n3 5 7 6\n";
  const std::string message = loadError(writeText("bowtie.off", off));
  EXPECT_NE(message.find("bowtie.off' is not vertex-manifold: 1 vertex(es)"), std::string::npos) << message;
  EXPECT_NE(message.find("the first is vertex 4 at (0, 0, 0)"), std::string::npos) << message;
}

TEST(MeshInput, MobiusStripIsNotOrientable) {
  constexpr int n = 12;
  std::string obj;
  for (int i = 0; i < n; ++i) {
    const double theta = 2.0 * std::numbers::pi * i / n;
    for (double w : {-0.3, 0.3}) {
      const double r = 1.0 + w * std::cos(theta / 2);
      obj += "v " + std::to_string(r * std::cos(theta)) + " " + std::to_string(r * std::sin(theta)) + " " +
             std::to_string(w * std::sin(theta / 2)) + "\n";
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i + 1, b = a + 1;
    // The last strip closes with the sides swapped: the half twist.
    const int c = i + 1 < n ? a + 2 : 2, d = i + 1 < n ? b + 2 : 1;
    obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + " " + std::to_string(c) + "\n";
  }
  const std::string message = loadError(writeText("mobius.obj", obj), {.fillHoles = true, .largestComponent = true});
  EXPECT_NE(message.find("mobius.obj' is not orientable"), std::string::npos) << message;
  EXPECT_NE(message.find("around the edge between vertex"), std::string::npos) << message;
}

TEST(MeshInput, SeveralComponentsNeedLargestComponent) {
  // A tetrahedron and, apart from it, an octahedron.
  std::string off = "OFF\n10 12 0\n" + std::string(kTetraVertices) +
                    "5 0 0\n3 0 0\n4 1 0\n4 -1 0\n4 0 1\n4 0 -1\n" + kTetraFaces;
  const int octa[8][3] = {{4, 6, 8}, {4, 8, 7}, {4, 7, 9}, {4, 9, 6}, {5, 8, 6}, {5, 7, 8}, {5, 9, 7}, {5, 6, 9}};
  for (const auto& f : octa) off += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  const fs::path path = writeText("two-parts.off", off);
  const std::string message = loadError(path);
  EXPECT_NE(message.find("two-parts.off' has 2 connected components (the largest has 8 of 12 triangles)"),
            std::string::npos) << message;
  EXPECT_NE(message.find("--largest-component"), std::string::npos) << message;

  const LoadedMesh loaded = loadMesh(path, {.largestComponent = true});
  EXPECT_EQ(loaded.report.componentsDropped, 1u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 8u);
  EXPECT_EQ(loaded.mesh.positions.size(), 6u);
  expectClosedOriented(loaded.mesh);
  EXPECT_GT(signedVolume(loaded.mesh), 0.0);
}

TEST(MeshInput, OpenMeshNeedsFillHoles) {
  // A cube without its top: one boundary loop of four edges.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  const fs::path path = writeText("open-box.obj", obj);
  const std::string message = loadError(path);
  EXPECT_NE(message.find("open-box.obj' is not closed: 1 boundary loop(s) with 4 edges"), std::string::npos) << message;
  EXPECT_NE(message.find("--fill-holes"), std::string::npos) << message;

  const LoadedMesh loaded = loadMesh(path, {.fillHoles = true});
  EXPECT_EQ(loaded.report.holesFilled, 1u);
  EXPECT_GE(loaded.report.holeTrianglesAdded, 2u);
  EXPECT_EQ(loaded.report.genus, 0);
  expectClosedOriented(loaded.mesh);
  // The lid is flat: fairing with the side walls fixed must not bulge it much.
  for (std::size_t v = 8; v < loaded.mesh.positions.size(); ++v) EXPECT_NEAR(loaded.mesh.positions[v].z, 1.0, 0.35);
  EXPECT_EQ(loaded.report.holesInflated, 0u);
}

// A flat sheet (a unit square of 16 x 16 cells in z = 0): its fair patch would be the sheet's
// own other side, a closed surface of no volume. It is inflated instead: a dome whose height
// is sqrt(u), -Laplacian(u) = 4 on the square, u = 0 on its sides; at the centre of a unit
// square u = 0.2947, a height of 0.543.
TEST(HoleFilling, AFlatSheetIsInflatedIntoADome) {
  constexpr int n = 16;
  std::string obj;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) obj += "v " + std::to_string(double(i) / n) + " " + std::to_string(double(j) / n) + " 0\n";
  auto at = [&](int i, int j) { return std::to_string(1 + j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      obj += "f " + at(i, j) + " " + at(i + 1, j) + " " + at(i + 1, j + 1) + "\nf " + at(i, j) + " " + at(i + 1, j + 1) +
             " " + at(i, j + 1) + "\n";
  const LoadedMesh loaded = loadMesh(writeText("sheet.obj", obj), {.fillHoles = true});
  EXPECT_EQ(loaded.report.holesFilled, 1u);
  EXPECT_EQ(loaded.report.holesInflated, 1u);
  EXPECT_EQ(loaded.report.genus, 0);
  expectClosedOriented(loaded.mesh);
  const std::size_t sheet = (n + 1) * (n + 1);
  double lowest = 0.0, highest = 0.0;
  for (std::size_t v = 0; v < loaded.mesh.positions.size(); ++v) {
    const double z = loaded.mesh.positions[v].z;
    if (v < sheet) {
      EXPECT_EQ(z, 0.0) << "sheet vertex " << v << " moved";
    }
    lowest = std::min(lowest, z);
    highest = std::max(highest, z);
  }
  // All of the dome on one side, about as high as the analytic centre.
  std::printf("flat sheet: dome height %.4f, volume %.4f, %zu triangles\n", std::max(-lowest, highest),
              signedVolume(loaded.mesh), loaded.mesh.triangles.size());
  EXPECT_TRUE(lowest == 0.0 || highest == 0.0) << lowest << " " << highest;
  EXPECT_NEAR(std::max(-lowest, highest), 0.543, 0.015);  // measured 0.547
  // Closed and outward: the volume is the dome's, between a flat disc's and the box's.
  EXPECT_GT(signedVolume(loaded.mesh), 0.25);  // measured 0.383
  EXPECT_LT(signedVolume(loaded.mesh), 0.543);

  // With inflation off, the fair patch lies in the sheet: a closed surface of no volume.
  TriangleMesh flat;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) flat.positions.push_back({double(i) / n, double(j) / n, 0.0});
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i;
      flat.triangles.push_back({a, a + 1, a + n + 2});
      flat.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  const cubist::HoleFillingResult kept = cubist::fillHoles(flat, {.inflation = 0.0});
  EXPECT_EQ(kept.holesFilled, 1u);
  EXPECT_EQ(kept.holesInflated, 0u);
  for (const glm::dvec3& p : flat.positions) EXPECT_NEAR(p.z, 0.0, 1e-9);
}

// ---- hole filling on a known surface -----------------------------------------------

TEST(HoleFilling, RestoresACutOutDiscCloseToTheOriginalSurface) {
  const LoadedMesh full = loadMesh(meshPath("bunny-small.off"));
  const double diagonal = cubist::boundingBox(full.mesh.positions).diagonal();
  // Cut a disc around a vertex on the bunny's back, then fill it again.
  const glm::dvec3 centre = full.mesh.positions[100];
  TriangleMesh cut;
  cut.positions = full.mesh.positions;
  for (const auto& t : full.mesh.triangles) {
    const glm::dvec3 c = (cut.positions[t[0]] + cut.positions[t[1]] + cut.positions[t[2]]) / 3.0;
    if (glm::length(c - centre) > 0.06 * diagonal) cut.triangles.push_back(t);
  }
  const std::size_t removed = full.mesh.triangles.size() - cut.triangles.size();
  ASSERT_GT(removed, 20u);
  ASSERT_EQ(cubist::findBoundaryLoops(cut.triangles).size(), 1u);

  const cubist::HoleFillingResult result = cubist::fillHoles(cut);
  EXPECT_EQ(result.holesFilled, 1u);
  EXPECT_EQ(cut.triangles.size(), full.mesh.triangles.size() - removed + result.trianglesAdded);
  expectClosedOriented(cut);
  // Similar density: about as many triangles as were cut out.
  EXPECT_GT(result.trianglesAdded, removed / 2);
  EXPECT_LT(result.trianglesAdded, removed * 2);
  // The faired patch follows the removed surface: distance to the original triangles.
  double worst = 0.0;
  for (std::size_t v = full.mesh.positions.size(); v < cut.positions.size(); ++v) {
    double nearest = std::numeric_limits<double>::max();
    for (const auto& t : full.mesh.triangles)
      nearest = std::min(nearest, pointTriangleDistance(cut.positions[v], full.mesh.positions[t[0]],
                                                        full.mesh.positions[t[1]], full.mesh.positions[t[2]]));
    worst = std::max(worst, nearest);
  }
  std::printf("cut disc: %zu triangles removed, %zu added, farthest new vertex %.4f of the diagonal\n", removed,
              result.trianglesAdded, worst / diagonal);
  EXPECT_LT(worst, 0.01 * diagonal);
}
