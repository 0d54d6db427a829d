// cubist-view --bench-scene's pieces that need no timing and no GPU: the reference reader
// (binary PLY of cubist-mesh-reference's one layout, levels.json), vertex normals, the camera
// distance for a share of the frame height, the LOD choice by projected Hausdorff distance,
// and the frame difference.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "camera.h"
#include "cubist/engine/error.h"
#include "image_difference.h"
#include "reference_mesh.h"
#include "runtime_test_support.h"

namespace cubist::test {
namespace {

namespace fs = std::filesystem;
using runtime::IndexedMesh;

const std::string kHeaderTail =
    "property float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar uint vertex_indices\n"
    "end_header\n";

void putU32(std::string& out, uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}

void putFloat(std::string& out, float f) {
  uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof(bits));
  putU32(out, bits);
}

// A tetrahedron, counter-clockwise from outside, in cubist-mesh-reference's layout; `header`
// replaces the standard one when given.
const float kCorners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const uint32_t kFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

std::string tetrahedronBody() {
  std::string body;
  for (const auto& c : kCorners)
    for (float f : c) putFloat(body, f);
  for (const auto& f : kFaces) {
    body.push_back(3);
    for (uint32_t v : f) putU32(body, v);
  }
  return body;
}

std::string tetrahedronPly(const std::string& header = "ply\nformat binary_little_endian 1.0\nelement vertex 4\n" +
                                                       kHeaderTail) {
  return header + tetrahedronBody();
}

fs::path writeFile(const std::string& name, const std::string& bytes) {
  const fs::path path = runtimeOutputDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// The reader refuses `bytes` with an InputError naming the file and mentioning `what`.
void expectRefused(const std::string& name, const std::string& bytes, const std::string& what) {
  SCOPED_TRACE(name);
  const fs::path path = writeFile(name, bytes);
  try {
    runtime::readBinaryPly(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(ReferencePly, ReadsTheWrittenLayout) {
  const IndexedMesh mesh = runtime::readBinaryPly(writeFile("tetrahedron.ply", tetrahedronPly()));
  ASSERT_EQ(mesh.positions.size(), 4u);
  ASSERT_EQ(mesh.indices.size(), 12u);
  for (std::size_t v = 0; v < 4; ++v)
    EXPECT_EQ(mesh.positions[v], glm::vec3(kCorners[v][0], kCorners[v][1], kCorners[v][2]));
  for (std::size_t f = 0; f < 4; ++f)
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(mesh.indices[3 * f + k], kFaces[f][k]);
  // Comments change nothing in the layout and are skipped.
  const IndexedMesh commented = runtime::readBinaryPly(writeFile(
      "tetrahedron-comment.ply",
      tetrahedronPly("ply\nformat binary_little_endian 1.0\ncomment made by hand\nelement vertex 4\n" + kHeaderTail)));
  EXPECT_EQ(commented.indices, mesh.indices);
}

TEST(ReferencePly, RefusesAnythingElseNamingTheFile) {
  const std::string v4 = "element vertex 4\n";
  expectRefused("empty.ply", "", "not a PLY");
  const fs::path missing = runtimeOutputDir() / "no-such-reference.ply";
  try {
    runtime::readBinaryPly(missing);
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string() + ": cannot be opened"), std::string::npos) << e.what();
  }
  expectRefused("text.ply", "solid nothing\n", "not a PLY");
  expectRefused("ascii.ply", tetrahedronPly("ply\nformat ascii 1.0\n" + v4 + kHeaderTail), "'format ascii 1.0' is not");
  expectRefused("big-endian.ply", tetrahedronPly("ply\nformat binary_big_endian 1.0\n" + v4 + kHeaderTail),
                "binary_big_endian");
  expectRefused("double.ply",
                tetrahedronPly("ply\nformat binary_little_endian 1.0\n" + v4 +
                               "property double x\nproperty float y\nproperty float z\nelement face 4\n"
                               "property list uchar uint vertex_indices\nend_header\n"),
                "property double x");
  expectRefused("normals.ply",
                tetrahedronPly("ply\nformat binary_little_endian 1.0\n" + v4 + "property float x\nproperty float y\n"
                               "property float z\nproperty float nx\nelement face 4\n"
                               "property list uchar uint vertex_indices\nend_header\n"),
                "header lines");
  expectRefused("int-indices.ply",
                tetrahedronPly("ply\nformat binary_little_endian 1.0\n" + v4 +
                               "property float x\nproperty float y\nproperty float z\nelement face 4\n"
                               "property list uchar int vertex_indices\nend_header\n"),
                "property list uchar int");
  expectRefused("no-end.ply", "ply\nformat binary_little_endian 1.0\n" + v4, "no end_header");
  const std::string good = tetrahedronPly();
  expectRefused("truncated.ply", good.substr(0, good.size() - 1), "truncated");
  expectRefused("trailing.ply", good + "x", "trailing bytes");

  // The data: a quad, an index out of range, a non-finite position.
  const std::size_t faces = good.size() - 4 * 13;
  std::string quad = good;
  quad[faces] = 4;
  expectRefused("quad.ply", quad, "face 0 has 4 corners");
  std::string outOfRange = good;
  outOfRange[faces + 13 + 1] = 9;  // face 1's first index
  expectRefused("out-of-range.ply", outOfRange, "face 1 refers to vertex 9 of 4");
  std::string nonFinite = good.substr(0, faces - 4 * 12);
  for (int v = 0; v < 4; ++v)
    for (int k = 0; k < 3; ++k) putFloat(nonFinite, v == 2 && k == 1 ? std::numeric_limits<float>::quiet_NaN() : 0.0f);
  nonFinite += good.substr(faces);
  expectRefused("nan.ply", nonFinite, "vertex 2 has a non-finite position");
}

// cubist-report's input pictures: OFF and OBJ with polygons as fans, OBJ's negative and v/vt/vn
// indices; a missing vertex or another format is refused naming the file (and line).
TEST(InputMesh, ReadsOffAndObjAsTriangles) {
  const IndexedMesh off = runtime::readTriangleMesh(
      writeFile("square.off", "OFF\n# a square and a triangle\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n"
                              "4 0 1 2 3\n3 1 4 2\n"));
  EXPECT_EQ(off.positions.size(), 5u);
  EXPECT_EQ(off.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
  const IndexedMesh obj = runtime::readTriangleMesh(
      writeFile("square.obj", "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n"
                              "f -4 -2 -1\n"));
  EXPECT_EQ(obj.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 2, 3}));
  for (const auto& [name, text, what] :
       {std::tuple<const char*, const char*, const char*>{"bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
                                                          "missing vertex"},
        {"bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2\nv 0 1 0\n", "bad.obj:3: a face has fewer than three corners"},
        {"short.off", "OFF\n3 1 0\n0 0 0\n", "ends early"},
        {"mesh.stl", "solid x\n", "OFF, OBJ"}}) {
    SCOPED_TRACE(name);
    const fs::path path = writeFile(name, text);
    try {
      runtime::readTriangleMesh(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

TEST(ReferencePly, VertexNormalsWeighTrianglesByArea) {
  // Vertex 0 is shared by a large triangle in z = 0 (normal +z, area 2) and a small one in
  // x = 0 (normal +x, area 0.125): its normal leans 16 : 1 towards +z.
  IndexedMesh mesh;
  mesh.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, -0.5f, 0}, {0, 0, 0.5f}};
  mesh.indices = {0, 1, 2, 0, 4, 3};
  const std::vector<glm::vec3> normals = runtime::vertexNormals(mesh);
  ASSERT_EQ(normals.size(), 5u);
  EXPECT_NEAR(glm::length(normals[0]), 1.0f, 1e-6f);
  EXPECT_NEAR(normals[0].z / normals[0].x, 16.0f, 1e-4f);
  EXPECT_NEAR(normals[0].y, 0.0f, 1e-6f);
  EXPECT_EQ(normals[1], glm::vec3(0, 0, 1));
  EXPECT_EQ(normals[3], glm::vec3(1, 0, 0));
  // A tetrahedron's normals point outwards.
  const IndexedMesh tetrahedron = runtime::readBinaryPly(writeFile("tetrahedron-normals.ply", tetrahedronPly()));
  const std::vector<glm::vec3> outward = runtime::vertexNormals(tetrahedron);
  for (std::size_t v = 0; v < 4; ++v)
    EXPECT_GT(glm::dot(outward[v], tetrahedron.positions[v] - glm::vec3(0.25f)), 0.0f) << "vertex " << v;
}

TEST(ReferenceLevels, ReadsTheListAndNamesWhatIsMissing) {
  const fs::path dir = runtimeOutputDir() / "reference-levels";
  fs::create_directories(dir);
  const std::string levels =
      R"({"format": "cubist-mesh-levels", "version": 1, "mesh_content_hash": "xxh3:0123456789abcdef",
          "diagonal": 2.0, "input": {"file": "input.ply", "triangles": 8},
          "levels": [{"file": "level-0.ply", "ratio": 1.0, "triangles": 8, "hausdorff": 0.0,
                      "hausdorff_relative": 0.0},
                     {"file": "level-1.ply", "ratio": 0.5, "triangles": 4, "hausdorff": 0.1,
                      "hausdorff_relative": 0.05}]})";
  writeFile("reference-levels/levels.json", levels);
  const runtime::ReferenceLevels read = runtime::readReferenceLevels(dir);
  EXPECT_EQ(read.meshContentHash, "xxh3:0123456789abcdef");
  EXPECT_EQ(read.input, dir / "input.ply");
  EXPECT_EQ(read.inputTriangles, 8u);
  EXPECT_EQ(read.diagonal, 2.0);
  ASSERT_EQ(read.levels.size(), 2u);
  EXPECT_EQ(read.levels[1].file, dir / "level-1.ply");
  EXPECT_EQ(read.levels[1].ratio, 0.5);
  EXPECT_EQ(read.levels[1].triangles, 4u);
  EXPECT_EQ(read.levels[1].hausdorff, 0.1);
  EXPECT_EQ(read.levels[1].hausdorffRelative, 0.05);

  const auto expectRefusedWith = [&](const std::string& text, const std::string& what) {
    SCOPED_TRACE(what);
    writeFile("reference-levels/levels.json", text);
    try {
      runtime::readReferenceLevels(dir);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find((dir / "levels.json").string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string noDistance = levels;
  noDistance.replace(noDistance.find("\"hausdorff\": 0.1,"), 17, "");
  expectRefusedWith(noDistance, "no field 'hausdorff'");
  expectRefusedWith("{not json", "is not JSON");
  std::string other = levels;
  other.replace(other.find("cubist-mesh-levels"), 18, "something-else");
  expectRefusedWith(other, "format 'something-else'");
  fs::remove(dir / "levels.json");
  expectRefusedWith("", "is not JSON");
  fs::remove(dir / "levels.json");
  EXPECT_THROW(runtime::readReferenceLevels(dir), InputError);
}

TEST(SceneCamera, SphereSpansTheShareOfTheHeight) {
  const float aspect = 16.0f / 9.0f;
  for (double share : {1.0, 0.3, 0.1}) {
    runtime::OrbitCamera camera{glm::vec3(1, 2, 3), 35.0f, 25.0f, runtime::distanceForHeightShare(2.0f, share)};
    const glm::mat4 vp = runtime::viewProjection(camera, aspect, 2.0f);
    float extreme = 0.0f;
    for (int i = 0; i < 4000; ++i) {  // points spread over the sphere
      const float z = -1.0f + 2.0f * (static_cast<float>(i) + 0.5f) / 4000.0f;
      const float phi = 2.39996f * static_cast<float>(i);
      const glm::vec3 dir(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
      const glm::vec4 clip = vp * glm::vec4(camera.target + 2.0f * dir, 1.0f);
      extreme = std::max(extreme, std::abs(clip.y / clip.w));
    }
    EXPECT_LE(extreme, share + 1e-4) << share;
    EXPECT_GT(extreme, 0.98 * share) << share;
  }
}

TEST(SceneCamera, PixelsPerUnitFollowTheProjection) {
  const float aspect = 16.0f / 9.0f;
  const uint32_t height = 720;
  for (float distance : {1.0f, 5.0f, 40.0f}) {
    runtime::OrbitCamera camera{glm::vec3(0.5f, -1.0f, 2.0f), 35.0f, 25.0f, distance};
    const glm::mat4 vp = runtime::viewProjection(camera, aspect, 0.5f);
    const double atCentre = runtime::pixelsPerUnit(vp, camera.target, height);
    const double halfFov = 0.5 * double(runtime::kFieldOfViewYDegrees) * std::numbers::pi / 180.0;
    const double expected = 0.5 * height / (double(distance) * std::tan(halfFov));
    EXPECT_NEAR(atCentre / expected, 1.0, 1e-5) << distance;
    // A short vertical step at the target, perpendicular to the view, moves that many pixels.
    const glm::vec3 back = glm::normalize(runtime::eyePosition(camera) - camera.target);
    const glm::vec3 up = glm::normalize(glm::vec3(0, 1, 0) - back * back.y);
    const float step = 1e-3f * distance;
    const glm::vec4 a = vp * glm::vec4(camera.target, 1.0f), b = vp * glm::vec4(camera.target + step * up, 1.0f);
    const double moved = 0.5 * height * double(std::abs(b.y / b.w - a.y / a.w));
    EXPECT_NEAR(moved / (double(step) * atCentre), 1.0, 2e-3) << distance;
  }
}

TEST(SceneLod, CoarsestLevelWithinTauPixels) {
  std::vector<runtime::ReferenceLevel> levels;
  const double distances[] = {0.0, 1e-3, 2e-3, 4e-3, 8e-3};
  for (int k = 0; k < 5; ++k) levels.push_back({"", 1.0 / (1 << k), uint64_t(1000) >> k, distances[k], 0.0});
  // 300 px per unit: 0, 0.3, 0.6, 1.2, 2.4 px.
  EXPECT_EQ(runtime::chooseLevel(levels, 300.0, 1.0), 2u);
  EXPECT_EQ(runtime::chooseLevel(levels, 300.0, 0.6), 2u);  // at the bound is within it
  EXPECT_EQ(runtime::chooseLevel(levels, 300.0, 0.5), 1u);
  EXPECT_EQ(runtime::chooseLevel(levels, 100.0, 1.0), 4u);  // far away: the coarsest
  EXPECT_EQ(runtime::chooseLevel(levels, 1e6, 1.0), 0u);    // close up: the input itself
  // By triangles and distances, not by position in the list.
  std::vector<runtime::ReferenceLevel> shuffled = {levels[3], levels[0], levels[4], levels[2], levels[1]};
  EXPECT_EQ(runtime::chooseLevel(shuffled, 300.0, 1.0), 3u);
  // None within the bound: the closest level.
  std::vector<runtime::ReferenceLevel> far = {levels[2], levels[4], levels[3]};
  EXPECT_EQ(runtime::chooseLevel(far, 1e6, 1.0), 0u);
}

runtime::RgbaImage filled(uint32_t width, uint32_t height, std::array<uint8_t, 3> rgb) {
  runtime::RgbaImage image{width, height, {}};
  for (uint32_t p = 0; p < width * height; ++p) image.pixels.insert(image.pixels.end(), {rgb[0], rgb[1], rgb[2], 255});
  return image;
}

void setPixel(runtime::RgbaImage& image, uint32_t x, uint32_t y, std::array<uint8_t, 3> rgb) {
  uint8_t* p = &image.pixels[4 * (y * image.width + x)];
  p[0] = rgb[0];
  p[1] = rgb[1];
  p[2] = rgb[2];
}

TEST(FrameDifference, CountsOnlyCoveredPixels) {
  const std::array<uint8_t, 3> bg = {4, 5, 6};
  runtime::RgbaImage a = filled(4, 3, bg), b = filled(4, 3, bg);
  runtime::ImageDifference d = runtime::compareFrames(a, b, bg);
  EXPECT_EQ(d.covered, 0u);
  EXPECT_EQ(d.meanAbsolute, 0.0);
  EXPECT_EQ(d.overThresholdShare, 0.0);

  setPixel(a, 0, 0, {100, 100, 100});  // equal in both
  setPixel(b, 0, 0, {100, 100, 100});
  setPixel(a, 1, 0, {100, 100, 100});  // off by 9 in one channel: over 8/255
  setPixel(b, 1, 0, {100, 109, 100});
  setPixel(a, 2, 1, {100, 100, 100});  // off by 8 in each: not over
  setPixel(b, 2, 1, {108, 92, 108});
  setPixel(a, 3, 2, {34, 5, 6});       // covered in a only: the background in b
  d = runtime::compareFrames(a, b, bg);
  EXPECT_EQ(d.covered, 4u);
  EXPECT_EQ(d.overThreshold, 2u);
  EXPECT_DOUBLE_EQ(d.overThresholdShare, 0.5);
  EXPECT_DOUBLE_EQ(d.meanAbsolute, (0.0 + 9.0 + 24.0 + 30.0) / 12.0);
  // Alpha is not compared.
  b.pixels[3] = 0;
  EXPECT_EQ(runtime::compareFrames(a, b, bg).meanAbsolute, d.meanAbsolute);
  // The rows the object takes: rows 0, 1 and 2 of a; rows 0 and 1 of b.
  EXPECT_DOUBLE_EQ(runtime::coveredHeightShare(a, bg), 1.0);
  EXPECT_DOUBLE_EQ(runtime::coveredHeightShare(b, bg), 2.0 / 3.0);

  EXPECT_THROW(runtime::compareFrames(a, filled(3, 4, bg), bg), std::invalid_argument);
}

}  // namespace
}  // namespace cubist::test
