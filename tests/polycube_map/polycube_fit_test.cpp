// A polycube fitted onto a mesh moved, scaled and turned away from it (polycube_fit.h).
#include <gtest/gtest.h>

#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "cubist/baker/common/surface_query.h"
#include "cubist/baker/polycube/polycube_fit.h"
#include "cubist/engine/polycube.h"
#include "generated_meshes.h"

namespace {

using namespace cubist;

// A bent run of five cells: no rotation of the axes but the identity takes it to itself.
Polycube bentRun() {
  return parsePolycube(R"({"format": "cubist-polycube", "version": 1, "cell_size": 0.2, "origin": [0, 0, 0],
                           "cells": [[0,0,0], [1,0,0], [2,0,0], [2,1,0], [2,1,1]]})",
                       "bent run");
}

TEST(PolycubeFit, RecoversTheScaleTurnAndPlaceOfTheMeshAndSlidesOntoIt) {
  const Polycube polycube = bentRun();
  const TriangleMesh triangles = triangulate(buildPolycubeSurface(polycube, "bent run").mesh);
  TriangleMesh mesh = test::roundedPolycubeMesh(polycube, 3, 10);
  // A quarter turn about z (x -> y, y -> -x), 1.5 times the size, moved off.
  const glm::dmat3 turn(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  const glm::dvec3 offset(0.3, -0.2, 0.1);
  for (glm::dvec3& p : mesh.positions) p = 1.5 * (turn * p) + offset;

  const PolycubeFit fit = fitPolycubeToMesh(triangles, mesh);
  std::printf("scale %.4f, mean distance %.5f after the similarity, %.5f after the fit\n", fit.scale,
              fit.meanDistanceRigid, fit.meanDistance);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(fit.rotation[c][r], turn[c][r], 0.05) << c << "," << r;
  EXPECT_NEAR(fit.scale, 1.5, 0.1);
  // Where the polycube's first corner lands against where the mesh's copy of it went.
  EXPECT_LT(glm::length(fit.translation - offset), 0.05);
  // The non-rigid part brings P's surface closer to M than the similarity can (the mesh's
  // corners are rounded): measured 0.00383 after the similarity, 0.00167 after the fit.
  EXPECT_LT(fit.meanDistance, 0.5 * fit.meanDistanceRigid);
  EXPECT_LT(fit.meanDistance, 0.01 * 1.5 * 0.2 * 3);
  // P's own vertices come first in the fitted surface, in their order.
  ASSERT_GE(fit.fitted.positions.size(), triangles.positions.size());
  const SurfaceQuery onMesh(mesh);
  for (std::size_t v = 0; v < triangles.positions.size(); ++v)
    EXPECT_LT(onMesh.closestPoint(fit.fitted.positions[v])->distance, 0.05) << "lattice vertex " << v;
}

}  // namespace
