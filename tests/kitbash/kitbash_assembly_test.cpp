// The assembly alone (no bake of the result), the parts' maps at levels 2: one of bunny-small's
// ears on spot's head at scale 2, so that each of its squares becomes four of P's, and M's
// vertices on them are evaluated between the ear map's grid vertices (the bilinear path).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "cubist/baker/kitbash/kitbash.h"

namespace cubist {
namespace {

const std::filesystem::path kRecipe = std::filesystem::path(CUBIST_CONTENT_DIR) / "test.kitbash.json";

KitbashResult assemble(int scale, const std::string& translation) {
  const std::string text = R"({"format": "cubist-kitbash", "version": 1, "parts": [
    {"name": "spot", "mesh": "meshes/spot.obj", "polycube": "spot.polycube.json", "strokes": "spot.strokes.json",
     "cells": "all"},
    {"name": "ear", "mesh": "meshes/bunny-small.off", "polycube": "bunny-small.polycube.json",
     "strokes": "bunny-small.strokes.json", "boxes": [[[1, 7, 0], [1, 7, 1]]],
     "rotation": [[0, 0, -1], [0, 1, 0], [1, 0, 0]], "scale": )" +
                           std::to_string(scale) + R"(, "translation": )" + translation + "}]}";
  BakeSettings settings;
  settings.levels = 2;
  WarningSink warnings;
  return assembleKitbash(parseKitbashRecipe(text, kRecipe), settings, KitbashOptions{}, warnings);
}

// V - E + F of the welded triangles, and whether every edge has two of them.
std::pair<long, bool> euler(const TriangleMesh& mesh) {
  std::set<std::pair<uint32_t, uint32_t>> directed;
  bool manifold = true;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) manifold = directed.insert({t[std::size_t(i)], t[std::size_t((i + 1) % 3)]}).second && manifold;
  for (const auto& [a, b] : directed) manifold = manifold && directed.count({b, a}) == 1;
  return {long(mesh.positions.size()) - long(directed.size() / 2) + long(mesh.triangles.size()), manifold};
}

TEST(KitbashAssembly, AnIntegerScaleSubdividesThePartsSquares) {
  const KitbashResult r = assemble(2, "[5, 0, 0]");  // the ear's cells 2x2x2 each, from y = 14 up
  ASSERT_EQ(r.parts.size(), 2u);
  // The ear: two tops and six sides at scale 1 (its bottoms lie on the head); four times as many.
  EXPECT_EQ(r.parts[1].squares, 32u);
  EXPECT_EQ(r.polycube.cells.size(), 618u + 16u);
  const auto [chi, manifold] = euler(r.mesh);
  EXPECT_TRUE(manifold);
  EXPECT_EQ(chi, 2);  // one closed sphere: M' is P's surface, the seam's vertices shared
  EXPECT_EQ(r.surface.genus, 0);
  for (const glm::dvec3& p : r.mesh.positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
  // The seam: the loop around the ear's 4 x 2 footprint, 2^3 vertices per square side.
  EXPECT_EQ(std::count(r.seamVertex.begin(), r.seamVertex.end(), uint8_t(1)), 12 * 8);
  EXPECT_EQ(r.seamStrokes, 1u);
  // The placement scales the ear by spot's cell over bunny-small's (5) times 2; the alignment
  // keeps it near that.
  EXPECT_NEAR(r.parts[1].placed.scale, 10.0, 1e-9);
  EXPECT_GT(r.parts[1].aligned.scale, 5.0);
  EXPECT_LT(r.parts[1].aligned.scale, 20.0);
}

}  // namespace
}  // namespace cubist
