#include <set>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "cubist/baker/strokes/strokes.h"
#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"
#include "off_reader.h"

namespace cubist {
namespace {

const std::string kContent = CUBIST_CONTENT_DIR;

TriangleMesh unitCube(int split) {
  std::ostringstream json;
  json << R"({"format": "cubist-polycube", "version": 1, "cell_size": 1, "origin": [0,0,0], "base_split": )" << split
       << R"(, "cells": [[0,0,0]]})";
  return triangulate(buildPolycubeSurface(parsePolycube(json.str(), "cube.json"), "cube.json").mesh);
}

std::set<std::pair<uint32_t, uint32_t>> edgesOf(const TriangleMesh& m) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& f : m.triangles)
    for (int e = 0; e < 3; ++e) edges.insert(std::minmax(f[e], f[(e + 1) % 3]));
  return edges;
}

// Every stroke is a path over edges of its surface whose points are the vertices' positions.
void expectOnSurface(const std::vector<SurfaceStroke>& strokes, const TriangleMesh& m) {
  const auto edges = edgesOf(m);
  for (const SurfaceStroke& s : strokes) {
    ASSERT_GE(s.vertices.size(), 2u) << s.name;
    ASSERT_EQ(s.points.size(), s.vertices.size());
    const std::size_t n = s.vertices.size();
    for (std::size_t k = 0; k < (s.closed ? n : n - 1); ++k)
      EXPECT_TRUE(edges.count(std::minmax(s.vertices[k], s.vertices[(k + 1) % n]))) << s.name << " step " << k;
    for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(s.points[k], m.positions[s.vertices[k]]);
  }
}

std::string strokeJson(const std::string& strokes, const std::string& extra = "") {
  return R"({"format": "cubist-strokes", "version": 1, )" + extra + R"("strokes": [)" + strokes + "]}";
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string parseError(const std::string& json) {
  return errorOf([&] { parseStrokes(json, "strokes.json"); });
}

// Strokes are artist data: the map settings older files carried are read past and named, for
// the bake to warn once for each; their values are not looked at.
TEST(Strokes, OldSettingsFieldsAreIgnoredAndNamed) {
  EXPECT_TRUE(parseStrokes(R"({"format": "cubist-strokes", "version": 1})", "s.json").ignoredSettings.empty());
  const cubist::StrokeFile file = parseStrokes(
      R"({"format": "cubist-strokes", "version": 1, "relax": true, "stretch": 9, "lattice_pairing": "nearest",
          "lattice_samples": "yes", "relax_conformal": 2, "relax_injective": 1})",
      "s.json");
  EXPECT_EQ(file.ignoredSettings, (std::vector<std::string>{"lattice_pairing", "lattice_samples", "relax",
                                                            "relax_conformal", "relax_injective", "stretch"}));
}

TEST(Strokes, ParseErrors) {
  EXPECT_EQ(parseError(strokeJson("")), "(no error)");
  EXPECT_EQ(parseError(R"({"format": "cubist-strokes", "version": 1})"), "(no error)");
  EXPECT_NE(parseError(R"({"format": "cubist-strokes", "version": 3})").find("version 3 is not supported (this build reads version 1)"),
            std::string::npos);
  EXPECT_NE(parseError(R"({"format": "cubist-polycube", "version": 1})").find("'format'"), std::string::npos);
  EXPECT_NE(parseError("{]").find("strokes.json: not valid JSON"), std::string::npos);
  const std::string p3 = "[[0,0,0],[1,0,0],[1,1,0]]";
  const std::string good = R"({"name": "a", "mesh": )" + p3 + R"(, "polycube": )" + p3 + "}";
  const std::string oneSided = R"({"name": "left-ear", "mesh": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,2,0]], "polycube": []})";
  EXPECT_EQ(parseError(strokeJson(good + "," + good + "," + oneSided)),
            "strokes.json: stroke 2 ('left-ear') has 5 points on the mesh but none on the polycube; every stroke needs both");
  EXPECT_NE(parseError(strokeJson(R"({"name": "b", "closed": "yes", "mesh": [], "polycube": []})"))
                .find("stroke 0 ('b') field 'closed' must be true or false"),
            std::string::npos);
  EXPECT_NE(parseError(strokeJson(R"({"name": "b", "mesh": [[0,0],[1,1,1]], "polycube": [[0,0,0],[1,1,1]]})"))
                .find("stroke 0 ('b') field 'mesh[0]' must be an [x, y, z] array"),
            std::string::npos);
  EXPECT_NE(parseError(strokeJson(R"({"name": 4})")).find("stroke 0 field 'name' must be a string"), std::string::npos);
  EXPECT_NE(parseError(strokeJson(R"({"closed": true, "mesh": [[0,0,0],[1,1,1]], "polycube": [[0,0,0],[1,1,1],[2,2,2]]})"))
                .find("stroke 0 has 2 point(s) on the mesh; a closed stroke needs at least 3"),
            std::string::npos);
  EXPECT_NE(parseError(strokeJson("", R"("control_points": [{"mesh": [0,0,0], "polycube": [0,0,0]}], )"))
                .find("'control_points' has 1 entries; give exactly two"),
            std::string::npos);
}

TEST(Strokes, ContentStrokesSnapOntoBunnyAndItsPolycube) {
  const StrokeFile file = readStrokes(kContent + "/bunny-small.strokes.json");
  ASSERT_GE(file.strokes.size(), 3u);
  ASSERT_LE(file.strokes.size(), 5u);
  const TriangleMesh mesh = test::readOff(kContent + "/meshes/bunny-small.off");
  const TriangleMesh cube =
      triangulate(buildPolycubeSurface(readPolycube(kContent + "/bunny-small.polycube.json"), "p").mesh);
  const SnappedStrokes s = snapStrokes(file, mesh, cube);
  ASSERT_EQ(s.meshStrokes.size(), s.polycubeStrokes.size());
  expectOnSurface(s.meshStrokes, s.mesh);
  expectOnSurface(s.polycubeStrokes, s.polycube);
  // The back and the saddle stroke cross once; both are split there, the ear loops stay whole.
  EXPECT_EQ(s.crossingCount, 1u);
  EXPECT_EQ(s.meshStrokes.size(), file.strokes.size() + 2);
  for (std::size_t i = 0; i < s.meshStrokes.size(); ++i) {
    EXPECT_EQ(s.meshStrokes[i].name, s.polycubeStrokes[i].name);
    EXPECT_EQ(s.meshStrokes[i].closed, s.polycubeStrokes[i].closed);
    EXPECT_EQ(s.meshStrokes[i].closed, file.strokes[s.meshStrokes[i].sourceStroke].closed);
  }
  // Inserted vertices lie on the original surfaces.
  const SurfaceQuery onMesh(mesh), onCube(cube);
  for (const auto& stroke : s.meshStrokes)
    for (const glm::dvec3& p : stroke.points) EXPECT_LT(onMesh.closestPoint(p)->distance, 1e-9);
  for (const auto& stroke : s.polycubeStrokes)
    for (const glm::dvec3& p : stroke.points) EXPECT_LT(onCube.closestPoint(p)->distance, 1e-9);
}

TEST(Strokes, FarPointNamesStrokeAndPoint) {
  StrokeFile file = readStrokes(kContent + "/bunny-small.strokes.json");
  file.strokes[1].meshPoints[2].y += 0.05;
  const TriangleMesh mesh = test::readOff(kContent + "/meshes/bunny-small.off");
  const TriangleMesh cube =
      triangulate(buildPolycubeSurface(readPolycube(kContent + "/bunny-small.polycube.json"), "p").mesh);
  const std::string e = errorOf([&] { snapStrokes(file, mesh, cube, {}, "bunny.strokes.json"); });
  EXPECT_NE(e.find("bunny.strokes.json: stroke 1 ('" + file.strokes[1].name + "') mesh point 2 is "), std::string::npos) << e;
  EXPECT_NE(e.find("move the point onto the surface or raise --snap-tolerance"), std::string::npos) << e;
  // A looser tolerance accepts it.
  EXPECT_NO_THROW(snapStrokes(file, mesh, cube, StrokeOptions{0.5, 8}));
}

const std::string kCross = R"({"name": "a", "mesh": [[0.1,1,0.5],[0.9,1,0.5]], "polycube": [[0.1,1,0.5],[0.9,1,0.5]]},
                              {"name": "b", "mesh": [[0.5,1,0.1],[0.5,1,0.9]], "polycube": [[0.5,1,0.1],[0.5,1,0.9]]})";

TEST(Strokes, CrossingStrokesAreSplitAndCounted) {
  const SnappedStrokes s = snapStrokes(parseStrokes(strokeJson(kCross), "s"), unitCube(4), unitCube(1));
  EXPECT_EQ(s.crossingCount, 1u);
  ASSERT_EQ(s.crossings.size(), 1u);
  EXPECT_EQ(s.crossings[0].strokes, (std::vector<std::size_t>{0, 1}));
  EXPECT_NEAR(glm::length(s.crossings[0].meshPoint - glm::dvec3(0.5, 1, 0.5)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(s.crossings[0].polycubePoint - glm::dvec3(0.5, 1, 0.5)), 0.0, 1e-12);
  ASSERT_EQ(s.meshStrokes.size(), 4u);
  ASSERT_EQ(s.polycubeStrokes.size(), 4u);
  const char* names[] = {"a/1", "a/2", "b/1", "b/2"};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.meshStrokes[i].name, names[i]);
    EXPECT_EQ(s.polycubeStrokes[i].name, names[i]);
  }
  EXPECT_EQ(s.meshStrokes[0].vertices.back(), s.crossings[0].meshVertex);
  EXPECT_EQ(s.meshStrokes[1].vertices.front(), s.crossings[0].meshVertex);
  EXPECT_EQ(s.polycubeStrokes[3].vertices.front(), s.crossings[0].polycubeVertex);
  expectOnSurface(s.meshStrokes, s.mesh);
  expectOnSurface(s.polycubeStrokes, s.polycube);
  // The polycube side runs on the 8 x 8 refined grid: a straight line across the face.
  EXPECT_EQ(s.polycubeStrokes[0].vertices.size(), 5u);  // x = 0.1, 0.125 .. 0.5 in steps of 1/8
}

TEST(Strokes, CrossingOnOneSideOnlyNamesBothStrokes) {
  const std::string strokes = R"({"name": "a", "mesh": [[0.1,1,0.5],[0.9,1,0.5]], "polycube": [[0.1,1,0.5],[0.9,1,0.5]]},
                                 {"name": "b", "mesh": [[0.5,1,0.1],[0.5,1,0.9]], "polycube": [[0.05,1,0.1],[0.05,1,0.9]]})";
  const std::string e = errorOf([&] { snapStrokes(parseStrokes(strokeJson(strokes), "s"), unitCube(4), unitCube(1), {}, "s.json"); });
  EXPECT_EQ(e.find("s.json: stroke 0 ('a') and stroke 1 ('b') meet 1 time(s) on the mesh but 0 on the polycube"), 0u) << e;
}

TEST(Strokes, ClosedLoopStaysClosed) {
  const std::string loop = R"({"name": "belt", "closed": true,
      "mesh": [[0.5,0.5,0],[1,0.5,0.5],[0.5,0.5,1],[0,0.5,0.5]],
      "polycube": [[0.5,0.5,0],[1,0.5,0.5],[0.5,0.5,1],[0,0.5,0.5]]})";
  const SnappedStrokes s = snapStrokes(parseStrokes(strokeJson(loop), "s"), unitCube(4), unitCube(1));
  ASSERT_EQ(s.meshStrokes.size(), 1u);
  EXPECT_TRUE(s.meshStrokes[0].closed);
  EXPECT_TRUE(s.polycubeStrokes[0].closed);
  EXPECT_EQ(s.meshStrokes[0].vertices.size(), 16u);     // 4 faces x 4 grid steps
  EXPECT_EQ(s.polycubeStrokes[0].vertices.size(), 32u); // 4 faces x 8 grid steps
  EXPECT_EQ(s.crossingCount, 0u);
  for (const glm::dvec3& p : s.polycubeStrokes[0].points) EXPECT_DOUBLE_EQ(p.y, 0.5);
  expectOnSurface(s.meshStrokes, s.mesh);
  expectOnSurface(s.polycubeStrokes, s.polycube);
}

TEST(Strokes, LoopCrossedTwiceIsCutIntoTwoPieces) {
  const std::string strokes = R"({"name": "belt", "closed": true,
      "mesh": [[0.5,0.5,0],[1,0.5,0.5],[0.5,0.5,1],[0,0.5,0.5]],
      "polycube": [[0.5,0.5,0],[1,0.5,0.5],[0.5,0.5,1],[0,0.5,0.5]]},
    {"name": "strap", "mesh": [[0.5,0.2,1],[0.5,1,0.5],[0.5,0.2,0]], "polycube": [[0.5,0.2,1],[0.5,1,0.5],[0.5,0.2,0]]})";
  const SnappedStrokes s = snapStrokes(parseStrokes(strokeJson(strokes), "s"), unitCube(4), unitCube(1));
  EXPECT_EQ(s.crossingCount, 2u);
  ASSERT_EQ(s.meshStrokes.size(), 5u);
  for (const auto& stroke : s.meshStrokes) EXPECT_FALSE(stroke.closed) << stroke.name;
  EXPECT_EQ(s.meshStrokes[0].vertices.front(), s.meshStrokes[1].vertices.back());
  EXPECT_EQ(s.meshStrokes[1].vertices.front(), s.meshStrokes[0].vertices.back());
  EXPECT_EQ(s.polycubeStrokes[4].name, "strap/3");
  expectOnSurface(s.meshStrokes, s.mesh);
  expectOnSurface(s.polycubeStrokes, s.polycube);
}

TEST(Strokes, ControlPointsSnap) {
  const std::string cps = R"("control_points": [{"mesh": [0.5,1.01,0.5], "polycube": [0.5,1,0.5]},
                                                {"mesh": [0.5,0,0.5], "polycube": [0.5,-0.01,0.5]}], )";
  const SnappedStrokes s = snapStrokes(parseStrokes(strokeJson("", cps), "s"), unitCube(2), unitCube(1));
  ASSERT_EQ(s.controlPoints.size(), 2u);
  EXPECT_NEAR(s.controlPoints[0].first.y, 1.0, 1e-12);
  EXPECT_NEAR(s.controlPoints[1].second.y, 0.0, 1e-12);
}

TEST(Strokes, RefineTrianglesSharesEdgeVertices) {
  const TriangleMesh r = refineTriangles(unitCube(1), 8);
  EXPECT_EQ(r.triangles.size(), 12u * 64u);
  EXPECT_EQ(r.positions.size(), 6u * 64u + 2u);
  EXPECT_EQ(edgesOf(r).size(), 3 * r.triangles.size() / 2);  // closed: every edge in two triangles
}

}  // namespace
}  // namespace cubist
