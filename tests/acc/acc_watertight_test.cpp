// Shared edges: both faces give bit-identical positions; normals agree across edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>

#include "acc_reference.h"
#include "cubist/engine/acc_patches.h"

namespace cubist {
namespace {

using acc_test::edgeParameter;

// Parameters w whose complement 1 - w is exact, and 1 - (1 - w) == w: dyadic ones and any
// float in [0.5, 1] (Sterbenz). The other face of the edge gets 1 - w.
std::vector<float> edgeParameters() {
  std::vector<float> ws;
  for (int i = 0; i <= 16; ++i) ws.push_back(static_cast<float>(i) / 16.0f);
  for (float w : {0.61803399f, 0.7f, 0.9f, 0.999f}) ws.push_back(w);
  return ws;
}

struct MeshCase {
  std::string name;
  QuadMesh mesh;
};

std::vector<MeshCase> meshCases() {
  return {{"cube", acc_test::cubeMesh()},
          {"subdivided cube", acc_test::subdivide(acc_test::cubeMesh(), 2)},
          {"torus", acc_test::torusMesh(8, 6)},
          {"tripod split 1", acc_test::tripodMesh(1)},
          {"tripod split 3", acc_test::tripodMesh(3)},
          {"bunny polycube", acc_test::bunnyPolycubeMesh()}};
}

bool sameBits(const glm::vec3& a, const glm::vec3& b) {
  return std::memcmp(&a, &b, sizeof(glm::vec3)) == 0;
}

TEST(AccWatertight, SharedEdgesAreBitIdentical) {
  for (const auto& [name, mesh] : meshCases()) {
    const AccPatches patches = buildAccPatches(mesh);
    const auto neighbours = acc_test::edgeNeighbours(mesh);
    int mismatches = 0;
    int mixedEdges = 0;
    for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
      for (int k = 0; k < 4; ++k) {
        const auto [g, l] = neighbours[f][k];
        if (patches.patches[f].kind != patches.patches[g].kind) ++mixedEdges;
        // Edges 0, 1 run with w from corner k to k+1, edges 2, 3 against it; the shared edge
        // runs the other way in the neighbour, so one of the two faces gets 1 - w.
        const bool sameWay = (k < 2) != (l < 2);
        for (float w : edgeParameters()) {
          const glm::vec2 a = edgeParameter(k, w);
          const glm::vec2 b = edgeParameter(l, sameWay ? w : 1.0f - w);
          const glm::vec3 pa = evaluate(patches, f, a.x, a.y).position;
          const glm::vec3 pb = evaluate(patches, g, b.x, b.y).position;
          if (!sameBits(pa, pb)) ++mismatches;
          // The canonical entry point gives the same floats.
          const bool reversed = (patches.patches[f].edgeFlags >> k) & 1u;
          if (!sameBits(evaluateEdge(patches, f, k, reversed ? 1.0f - w : w), pa)) ++mismatches;
        }
      }
    }
    EXPECT_EQ(mismatches, 0) << name;
    if (name == "subdivided cube" || name == "tripod split 3") {
      EXPECT_GT(mixedEdges, 0) << name << " should have Regular/Gregory neighbours";
    }
  }
}

// Every face at a vertex returns the same limit point there, whatever its valence.
TEST(AccWatertight, CornersAreBitIdenticalAroundEachVertex) {
  const QuadMesh mesh = acc_test::tripodMesh(2);
  const AccPatches patches = buildAccPatches(mesh);
  const glm::vec2 corners[4] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
  std::vector<glm::vec3> first(mesh.positions.size());
  std::vector<bool> seen(mesh.positions.size(), false);
  int mismatches = 0;
  for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
    for (int k = 0; k < 4; ++k) {
      const uint32_t vertex = mesh.quads[f][k];
      const glm::vec3 p = evaluate(patches, f, corners[k].x, corners[k].y).position;
      if (!seen[vertex]) {
        seen[vertex] = true;
        first[vertex] = p;
      } else if (!sameBits(first[vertex], p)) {
        ++mismatches;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

// Normals are unit and continuous across edges: Regular/Regular edges are C1, and ACC-2's
// Gregory patches meet their neighbours (Gregory or Regular) with a common tangent plane
// along the whole edge, so what remains is float rounding. Measured maxima: Regular pairs
// 2.2e-6 rad, any pair 5.9e-6 rad (tripod, split 3); unit length within 1.2e-7.
TEST(AccWatertight, NormalsNearlyContinuousAcrossEdges) {
  for (const auto& [name, mesh] : meshCases()) {
    const AccPatches patches = buildAccPatches(mesh);
    const auto neighbours = acc_test::edgeNeighbours(mesh);
    double worstRegular = 0.0;
    double worstAny = 0.0;
    double worstUnit = 0.0;
    for (uint32_t f = 0; f < mesh.quads.size(); ++f) {
      for (int k = 0; k < 4; ++k) {
        const auto [g, l] = neighbours[f][k];
        const bool sameWay = (k < 2) != (l < 2);
        for (float w : edgeParameters()) {
          const glm::vec2 a = edgeParameter(k, w);
          const glm::vec2 b = edgeParameter(l, sameWay ? w : 1.0f - w);
          const glm::vec3 na = evaluate(patches, f, a.x, a.y).normal;
          const glm::vec3 nb = evaluate(patches, g, b.x, b.y).normal;
          worstUnit = std::max(worstUnit, double(std::abs(glm::length(na) - 1.0f)));
          const double angle = acc_test::angleBetween(na, nb);
          worstAny = std::max(worstAny, angle);
          const bool regular = patches.patches[f].kind == AccPatchKind::Regular &&
                               patches.patches[g].kind == AccPatchKind::Regular;
          if (regular) worstRegular = std::max(worstRegular, angle);
        }
      }
    }
    EXPECT_LT(worstUnit, 1e-6) << name;
    EXPECT_LT(worstRegular, 1e-5) << name;
    EXPECT_LT(worstAny, 1e-4) << name;
  }
}

}  // namespace
}  // namespace cubist
