// PLY triangle strips (ply_strips.h): small generated files in every encoding, decoded to the
// exact triangles with their windings, loaded as closed meshes; and the Stanford-scan igea
// from ../shared/corpus when it is there.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "cubist/baker/input/hole_filling.h"
#include "cubist/baker/input/mesh_input.h"
#include "cubist/baker/input/ply_strips.h"
#include "cubist/engine/error.h"

namespace fs = std::filesystem;
using Triangle = std::array<uint32_t, 3>;

namespace {

fs::path writeBytes(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::path(CUBIST_TEST_OUTPUT_DIR) / "ply_strips";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return dir / name;
}

template <typename T>
void appendBytes(std::string& out, T value, bool bigEndian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

// A unit cube as triangle strips, wound outwards: the four sides as one strip around (8
// triangles), a -1, then top and bottom as two-triangle strips joined by repeated indices (a
// jump that makes four triangles with a repeated corner, as strippers write them).
const std::vector<std::array<float, 3>> kCubeVertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const std::vector<int32_t> kCubeStrips = {4, 0, 5, 1, 6, 2, 7, 3, 4, 0, -1,  // sides
                                          4, 5, 7, 6, 6, 0,                   // top, then the jump
                                          0, 3, 1, 2};                        // bottom
// The triangles those strips stand for (triangle i of a run winds like triangle 0).
const std::vector<Triangle> kCubeTriangles = {{4, 0, 5}, {5, 0, 1}, {5, 1, 6}, {6, 1, 2}, {6, 2, 7}, {7, 2, 3},
                                              {7, 3, 4}, {4, 3, 0}, {4, 5, 7}, {7, 5, 6}, {0, 3, 1}, {1, 3, 2}};

std::string header(const char* format, const char* coordinate, const char* count, const char* index,
                   bool withFaceElement) {
  std::string h = std::string("ply\nformat ") + format + " 1.0\ncomment made by ply_strips_test\n" +
                  "element vertex 8\nproperty " + coordinate + " x\nproperty " + coordinate + " y\nproperty " +
                  coordinate + " z\nproperty uchar confidence\n";
  if (withFaceElement) h += "element face 0\nproperty list uchar int vertex_indices\n";
  h += std::string("element tristrips 1\nproperty list ") + count + " " + index + " vertex_indices\nend_header\n";
  return h;
}

std::string asciiCube(const std::vector<int32_t>& strips = kCubeStrips) {
  std::string ply = header("ascii", "float", "int", "int", true);
  for (const auto& p : kCubeVertices) ply += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " 7\n";
  ply += std::to_string(strips.size());
  for (int32_t i : strips) {
    ply += ' ';
    ply += std::to_string(i);
  }
  ply += '\n';
  return ply;
}

std::string binaryCube(bool bigEndian) {
  std::string ply = header(bigEndian ? "binary_big_endian" : "binary_little_endian", "double", "uint", "int", false);
  for (const auto& p : kCubeVertices) {
    for (float c : p) appendBytes(ply, double{c}, bigEndian);
    appendBytes(ply, uint8_t{7}, bigEndian);
  }
  appendBytes(ply, static_cast<uint32_t>(kCubeStrips.size()), bigEndian);
  for (int32_t i : kCubeStrips) appendBytes(ply, i, bigEndian);
  return ply;
}

std::vector<Triangle> soupTriangles(const cubist::mesh_checks::PolygonSoup& soup) {
  std::vector<Triangle> triangles;
  for (std::size_t f = 0; f < soup.faceCount(); ++f) {
    EXPECT_EQ(soup.faceStart[f + 1] - soup.faceStart[f], 3u);
    const uint32_t* c = soup.indices.data() + soup.faceStart[f];
    triangles.push_back({c[0], c[1], c[2]});
  }
  return triangles;
}

double signedVolume(const cubist::TriangleMesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
    volume += glm::dot(mesh.positions[t[0]], glm::cross(mesh.positions[t[1]], mesh.positions[t[2]])) / 6.0;
  return volume;
}

std::string loadError(const fs::path& path) {
  try {
    cubist::loadMesh(path);
  } catch (const cubist::InputError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(PlyStrips, EveryEncodingDecodesToTheSameWoundTriangles) {
  const std::pair<const char*, std::string> files[] = {
      {"cube-ascii.ply", asciiCube()}, {"cube-le.ply", binaryCube(false)}, {"cube-be.ply", binaryCube(true)}};
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    const fs::path path = writeBytes(name, bytes);
    ASSERT_TRUE(cubist::plyHasTriangleStrips(path));
    const cubist::mesh_checks::PolygonSoup soup = cubist::readPlyWithStrips(path);
    ASSERT_EQ(soup.positions.size(), 8u);
    for (std::size_t v = 0; v < 8; ++v)
      for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(soup.positions[v][axis], kCubeVertices[v][axis]);
    // Exactly these triangles with these windings (each up to rotation of its corners).
    std::vector<Triangle> got = soupTriangles(soup);
    ASSERT_EQ(got.size(), kCubeTriangles.size());
    for (std::size_t t = 0; t < got.size(); ++t) {
      const Triangle& want = kCubeTriangles[t];
      std::rotate(got[t].begin(), std::min_element(got[t].begin(), got[t].end()), got[t].end());
      Triangle w = want;
      std::rotate(w.begin(), std::min_element(w.begin(), w.end()), w.end());
      EXPECT_EQ(got[t], w) << "triangle " << t;
      const glm::dvec3 a = soup.positions[want[0]], b = soup.positions[want[1]], c = soup.positions[want[2]];
      EXPECT_GT(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0 - glm::dvec3(0.5)), 0.0) << "triangle " << t;
    }
    // Kept, the joining triangles are there too (and would be the loader's to drop).
    EXPECT_EQ(cubist::readPlyWithStrips(path, nullptr, {.skipJoiningTriangles = false}).faceCount(),
              kCubeTriangles.size() + 4);

    const cubist::LoadedMesh loaded = cubist::loadMesh(path);
    EXPECT_EQ(loaded.report.inputFaces, 12u);
    EXPECT_EQ(loaded.report.degenerateFacesDropped, 0u);
    EXPECT_EQ(loaded.mesh.triangles.size(), 12u);
    EXPECT_EQ(loaded.report.genus, 0);
    EXPECT_TRUE(cubist::findBoundaryLoops(loaded.mesh.triangles).empty());
    EXPECT_NEAR(signedVolume(loaded.mesh), 1.0, 1e-12);
  }
}

TEST(PlyStrips, AFileWithoutStripsStaysWithTheOrdinaryReader) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const fs::path path = writeBytes("tetra-faces.ply", ply);
  EXPECT_FALSE(cubist::plyHasTriangleStrips(path));
  EXPECT_EQ(cubist::loadMesh(path).mesh.triangles.size(), 4u);
}

TEST(PlyStrips, BadIndexAndTruncationAreNamed) {
  std::vector<int32_t> strips = kCubeStrips;
  strips.back() = 9;  // of 8 vertices
  const std::string message = loadError(writeBytes("bad-index.ply", asciiCube(strips)));
  EXPECT_NE(message.find("bad-index.ply': triangle strip 0 (entry 20) uses vertex index 9 but the file has 8 vertices"),
            std::string::npos)
      << message;

  std::string cut = binaryCube(false);
  cut.resize(cut.size() - 6);
  const std::string truncated = loadError(writeBytes("truncated.ply", cut));
  EXPECT_NE(truncated.find("cannot read mesh '"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("truncated.ply': the file ends before its last element"), std::string::npos) << truncated;
}

// The Stanford-scan igea (../shared/corpus, not part of the project): one strip over
// 134,345 vertices that is a closed genus-0 surface of about 269K triangles.
TEST(PlyStrips, CorpusIgeaReadsAsAClosedSurface) {
  const fs::path igea = fs::path(CUBIST_SOURCE_DIR) / ".." / "shared" / "corpus" / "igea.ply";
  if (!fs::exists(igea)) GTEST_SKIP() << igea << " is not there (the shared corpus is optional)";
  ASSERT_TRUE(cubist::plyHasTriangleStrips(igea));
  const cubist::LoadedMesh loaded = cubist::loadMesh(igea);
  EXPECT_EQ(loaded.report.inputVertices, 134345u);
  EXPECT_GT(loaded.mesh.triangles.size(), 268000u);
  EXPECT_LT(loaded.mesh.triangles.size(), 269000u);
  EXPECT_EQ(loaded.report.genus, 0);
  EXPECT_TRUE(cubist::findBoundaryLoops(loaded.mesh.triangles).empty());
  EXPECT_GT(signedVolume(loaded.mesh), 0.0);
}
