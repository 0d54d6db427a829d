#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"
#include "off_reader.h"

namespace cubist {
namespace {

std::string polycubeJson(const std::vector<glm::ivec3>& cells, const std::string& extra = "") {
  std::string text = R"({"format": "cubist-polycube", "version": 1, "cell_size": 0.5, "origin": [1, 2, 3], )";
  text += extra + R"("cells": [)";
  for (std::size_t i = 0; i < cells.size(); ++i)
    text += (i ? ", [" : "[") + std::to_string(cells[i].x) + "," + std::to_string(cells[i].y) + "," +
            std::to_string(cells[i].z) + "]";
  return text + "]}";
}

PolycubeSurface surfaceOf(const std::vector<glm::ivec3>& cells, const std::string& extra = "") {
  return buildPolycubeSurface(parsePolycube(polycubeJson(cells, extra), "test.json"), "test.json");
}

std::string surfaceError(const std::vector<glm::ivec3>& cells) {
  try {
    surfaceOf(cells);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string parseError(const std::string& json) {
  try {
    parsePolycube(json, "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

glm::dvec3 quadNormal(const QuadMesh& m, std::size_t q) {
  const auto& f = m.quads[q];
  return glm::cross(m.positions[f[2]] - m.positions[f[0]], m.positions[f[3]] - m.positions[f[1]]);
}

glm::dvec3 axisVector(int axis) {
  glm::dvec3 n(0.0);
  n[axis / 2] = axis % 2 == 0 ? 1.0 : -1.0;
  return n;
}

// Every quad's normal must point along its square's outward axis.
void expectOutward(const PolycubeSurface& s) {
  ASSERT_EQ(s.quadSquare.size(), s.mesh.quads.size());
  for (std::size_t q = 0; q < s.mesh.quads.size(); ++q) {
    const glm::dvec3 n = glm::normalize(quadNormal(s.mesh, q));
    EXPECT_NEAR(glm::dot(n, axisVector(s.squareAxis[s.quadSquare[q]])), 1.0, 1e-12) << "quad " << q;
  }
}

TEST(Polycube, SingleCube) {
  const PolycubeSurface s = surfaceOf({{0, 0, 0}});
  EXPECT_EQ(s.squareAxis.size(), 6u);
  EXPECT_EQ(s.mesh.quads.size(), 6u);
  EXPECT_EQ(s.mesh.positions.size(), 8u);
  EXPECT_EQ(s.genus, 0);
  expectOutward(s);
  const BoundingBox box = boundingBox(s.mesh.positions);
  EXPECT_EQ(box.min, glm::dvec3(1, 2, 3));
  EXPECT_EQ(box.max, glm::dvec3(1.5, 2.5, 3.5));
  for (uint8_t axis = 0; axis < 6; ++axis) EXPECT_EQ(std::count(s.squareAxis.begin(), s.squareAxis.end(), axis), 1);
}

TEST(Polycube, RotationTurnsTheLatticeAboutTheOrigin) {
  // A quarter turn about z: the lattice's x axis is world y.
  const PolycubeSurface s = surfaceOf({{0, 0, 0}, {1, 0, 0}}, R"("rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]], )");
  ASSERT_EQ(s.mesh.positions.size(), 12u);
  glm::dvec3 lo(1e9), hi(-1e9);
  for (const glm::dvec3& p : s.mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  EXPECT_EQ(lo, glm::dvec3(0.5, 2.0, 3.0));  // origin (1, 2, 3); two cells of 0.5 along world y
  EXPECT_EQ(hi, glm::dvec3(1.0, 3.0, 3.5));
  EXPECT_EQ(s.genus, 0);
  EXPECT_NE(parseError(polycubeJson({{0, 0, 0}}, R"("rotation": [[2, 0, 0], [0, 1, 0], [0, 0, 1]], )"))
                .find("field 'rotation' is not a rotation"),
            std::string::npos);
  EXPECT_NE(parseError(polycubeJson({{0, 0, 0}}, R"("rotation": [[-1, 0, 0], [0, 1, 0], [0, 0, 1]], )"))
                .find("determinant +1"),
            std::string::npos);  // a mirror
  EXPECT_NE(parseError(polycubeJson({{0, 0, 0}}, R"("rotation": [1, 0, 0], )")).find("3 rows of 3 numbers"),
            std::string::npos);
}

TEST(Polycube, BaseSplitThree) {
  const PolycubeSurface s = surfaceOf({{0, 0, 0}}, R"("base_split": 3, )");
  EXPECT_EQ(s.squareAxis.size(), 6u);
  EXPECT_EQ(s.mesh.quads.size(), 54u);
  EXPECT_EQ(s.mesh.positions.size(), 56u);  // 6 k^2 + 2 for a welded cube
  EXPECT_EQ(s.genus, 0);
  expectOutward(s);
  for (uint32_t square = 0; square < 6; ++square)
    EXPECT_EQ(std::count(s.quadSquare.begin(), s.quadSquare.end(), square), 9);
}

TEST(Polycube, LShape) {
  const PolycubeSurface s = surfaceOf({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
  EXPECT_EQ(s.squareAxis.size(), 14u);
  EXPECT_EQ(s.mesh.positions.size(), 16u);
  EXPECT_EQ(s.genus, 0);
  expectOutward(s);
}

TEST(Polycube, RingOfEightHasGenusOne) {
  std::vector<glm::ivec3> cells;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      if (x != 1 || y != 1) cells.push_back({x, y, 0});
  const PolycubeSurface s = surfaceOf(cells);
  EXPECT_EQ(s.genus, 1);
  EXPECT_EQ(s.squareAxis.size(), 32u);
  expectOutward(s);
}

TEST(Polycube, EdgeContactNamesBothCells) {
  const std::string e = surfaceError({{1, 0, 0}, {2, 1, 0}});
  EXPECT_NE(e.find("test.json: cells [1,0,0] and [2,1,0] touch only along an edge"), std::string::npos) << e;
  EXPECT_NE(e.find("[2,0,0]"), std::string::npos) << e;
  EXPECT_NE(e.find("[1,1,0]"), std::string::npos) << e;
}

TEST(Polycube, EdgeContactInsideALargerShapeIsFound) {
  // A face-connected U whose two arms touch diagonally along an edge.
  const std::string e = surfaceError({{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {1, 2, 0}, {2, 2, 0}, {2, 1, 0}, {1, 0, 1},
                                      {1, 0, 0}, {2, 0, 1}});
  EXPECT_NE(e.find("touch only along an edge"), std::string::npos) << e;
}

TEST(Polycube, CornerContactNamesBothCells) {
  const std::string e = surfaceError({{0, 0, 0}, {1, 1, 1}});
  EXPECT_NE(e.find("cells [0,0,0] and [1,1,1] touch only at a corner"), std::string::npos) << e;
}

TEST(Polycube, EmptyCellsMeetingAtACornerAreRefused) {
  std::vector<glm::ivec3> cells;
  for (int b = 1; b < 7; ++b) cells.push_back({b & 1, (b >> 1) & 1, (b >> 2) & 1});
  const std::string e = surfaceError(cells);
  EXPECT_NE(e.find("empty cells"), std::string::npos) << e;
  EXPECT_NE(e.find("[0,0,0]"), std::string::npos) << e;
  EXPECT_NE(e.find("[1,1,1]"), std::string::npos) << e;
}

TEST(Polycube, SeparatePiecesAreRefused) {
  const std::string e = surfaceError({{0, 0, 0}, {5, 5, 5}});
  EXPECT_NE(e.find("cell [5,5,5] is not face-connected to cell [0,0,0]"), std::string::npos) << e;
}

TEST(Polycube, EnclosedCavityIsRefused) {
  std::vector<glm::ivec3> cells;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        if (x != 1 || y != 1 || z != 1) cells.push_back({x, y, z});
  const std::string e = surfaceError(cells);
  EXPECT_NE(e.find("empty cavity (around empty cell [1,1,1])"), std::string::npos) << e;
}

TEST(Polycube, JsonErrors) {
  const std::string ok = polycubeJson({{0, 0, 0}});
  EXPECT_EQ(parseError(ok), "(no error)");
  EXPECT_NE(parseError("{ not json").find("p.json: not valid JSON"), std::string::npos);
  EXPECT_NE(parseError("[1,2]").find("top level must be a JSON object"), std::string::npos);
  const std::string v2 = parseError(R"({"format": "cubist-polycube", "version": 2})");
  EXPECT_NE(v2.find("version 2 is not supported (this build reads version 1)"), std::string::npos) << v2;
  EXPECT_NE(parseError(R"({"format": "cubist-strokes", "version": 1})").find("'format'"), std::string::npos);
  EXPECT_NE(parseError(R"({"version": 1})").find("missing field 'format'"), std::string::npos);
  const std::string head = R"({"format": "cubist-polycube", "version": 1, )";
  EXPECT_NE(parseError(head + R"("origin": [0,0,0], "cells": [[0,0,0]]})").find("missing field 'cell_size'"),
            std::string::npos);
  EXPECT_NE(parseError(head + R"("cell_size": "big", "origin": [0,0,0], "cells": [[0,0,0]]})")
                .find("'cell_size' must be a number"),
            std::string::npos);
  EXPECT_NE(parseError(head + R"("cell_size": 0, "origin": [0,0,0], "cells": [[0,0,0]]})")
                .find("'cell_size' must be greater than 0"),
            std::string::npos);
  EXPECT_NE(parseError(head + R"("cell_size": 1, "origin": [0,0], "cells": [[0,0,0]]})").find("'origin'"),
            std::string::npos);
  EXPECT_NE(parseError(head + R"("cell_size": 1, "origin": [0,0,0], "cells": []})").find("'cells' is empty"),
            std::string::npos);
  EXPECT_NE(parseError(head + R"("cell_size": 1, "origin": [0,0,0], "cells": [[0,0,0.5]]})").find("'cells[0]'"),
            std::string::npos);
  const std::string dup = parseError(polycubeJson({{0, 0, 0}, {1, 0, 0}, {0, 0, 0}}));
  EXPECT_NE(dup.find("cell [0,0,0] is listed more than once (again at cells[2])"), std::string::npos) << dup;
  EXPECT_NE(parseError(polycubeJson({{0, 0, 0}}, R"("base_split": 0, )")).find("'base_split' is 0"),
            std::string::npos);
  EXPECT_NE(parseError(polycubeJson({{0, 0, 0}}, R"("base_split": 17, )")).find("'base_split' is 17"),
            std::string::npos);
  EXPECT_NE(parseError(polycubeJson({{0, 0, 0}}, R"("base_split": 2.5, )")).find("'base_split' must be an integer"),
            std::string::npos);
}

// "unsimplified" names the cells an automatic polycube's simplification changed: the polycube
// they give back lists its cells in the voxels' order (z, then y, then x), whatever the file's.
TEST(Polycube, UnsimplifiedCellsGiveBackThePolycubeBeforeTheSimplification) {
  const Polycube plain = parsePolycube(polycubeJson({{0, 0, 0}, {1, 0, 0}}), "p.json");
  EXPECT_FALSE(hasUnsimplified(plain));
  const Polycube simplified = parsePolycube(
      polycubeJson({{1, 0, 0}, {0, 0, 0}, {0, 1, 0}},
                   R"("unsimplified": {"add_cells": [[0, 0, 1]], "remove_cells": [[0, 1, 0]]}, )"),
      "p.json");
  ASSERT_TRUE(hasUnsimplified(simplified));
  EXPECT_EQ(simplified.cells.size(), 3u);
  const Polycube unsimplified = unsimplifiedPolycube(simplified);
  EXPECT_FALSE(hasUnsimplified(unsimplified));
  EXPECT_EQ(unsimplified.cells, (std::vector<glm::ivec3>{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}));
  EXPECT_EQ(unsimplified.cellSize, simplified.cellSize);
  EXPECT_EQ(unsimplified.origin, simplified.origin);
}

TEST(Polycube, UnsimplifiedCellsThatDoNotFitAreRefusedByName) {
  const auto with = [](const std::string& unsimplified) {
    return parseError(polycubeJson({{0, 0, 0}, {1, 0, 0}}, R"("unsimplified": )" + unsimplified + ", "));
  };
  EXPECT_EQ(with(R"({"add_cells": [], "remove_cells": [[1,0,0]]})"), "(no error)");
  const std::string added = with(R"({"add_cells": [[1,0,0]], "remove_cells": []})");
  EXPECT_NE(added.find("cell [1,0,0] in 'unsimplified.add_cells' is already one of the polycube's cells"),
            std::string::npos) << added;
  const std::string removed = with(R"({"add_cells": [], "remove_cells": [[5,0,0]]})");
  EXPECT_NE(removed.find("cell [5,0,0] in 'unsimplified.remove_cells' is not one of the polycube's cells"),
            std::string::npos) << removed;
  EXPECT_NE(with(R"({"add_cells": [[2,0,0], [2,0,0]], "remove_cells": []})").find("listed more than once"),
            std::string::npos);
  EXPECT_NE(with(R"({"add_cells": []})").find("missing field 'remove_cells'"), std::string::npos);
  EXPECT_NE(with(R"([1])").find("'unsimplified' must be an object"), std::string::npos);
  EXPECT_NE(with(R"({"add_cells": [[0,0]], "remove_cells": []})").find("'unsimplified.add_cells[0]'"),
            std::string::npos);
  EXPECT_NE(with(R"({"add_cells": [], "remove_cells": [[0,0,0], [1,0,0]]})").find("removes every cell"),
            std::string::npos);
}

TEST(Polycube, MissingFileIsAnInputError) {
  EXPECT_THROW(readPolycube(std::string(CUBIST_TEST_OUTPUT_DIR) + "/no-such.polycube.json"), InputError);
}

TEST(Polycube, TriangulateKeepsOrientation) {
  const PolycubeSurface s = surfaceOf({{0, 0, 0}, {1, 0, 0}}, R"("base_split": 2, )");
  const TriangleMesh t = triangulate(s.mesh);
  ASSERT_EQ(t.triangles.size(), 2 * s.mesh.quads.size());
  EXPECT_EQ(t.positions.size(), s.mesh.positions.size());
  for (std::size_t i = 0; i < t.triangles.size(); ++i) {
    const auto& f = t.triangles[i];
    const glm::dvec3 n = glm::cross(t.positions[f[1]] - t.positions[f[0]], t.positions[f[2]] - t.positions[f[0]]);
    EXPECT_GT(glm::dot(n, quadNormal(s.mesh, i / 2)), 0.0) << "triangle " << i;
  }
}

TEST(Polycube, BunnyContentIsManifoldGenusZeroAndOverlapsTheMesh) {
  const std::string content = CUBIST_CONTENT_DIR;
  const Polycube p = readPolycube(content + "/bunny-small.polycube.json");
  EXPECT_GE(p.cells.size(), 40u);
  EXPECT_LE(p.cells.size(), 120u);
  const PolycubeSurface s = buildPolycubeSurface(p, "bunny-small.polycube.json");
  EXPECT_EQ(s.genus, 0);
  expectOutward(s);
  const BoundingBox pb = boundingBox(s.mesh.positions);
  const BoundingBox mb = boundingBox(test::readOff(content + "/meshes/bunny-small.off").positions);
  for (int d = 0; d < 3; ++d) {
    const double overlap = std::min(pb.max[d], mb.max[d]) - std::max(pb.min[d], mb.min[d]);
    EXPECT_GT(overlap, 0.7 * (mb.max[d] - mb.min[d])) << "axis " << d;
  }
}

}  // namespace
}  // namespace cubist
