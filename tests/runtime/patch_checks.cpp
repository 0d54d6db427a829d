#include "patch_checks.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/displacement_sampling.h"

namespace cubist::test {
namespace {

using Key = std::tuple<uint32_t, uint32_t, uint32_t>;  // face, u bits, v bits

uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

bool samePosition(const gpu::CapturedVertex& a, const gpu::CapturedVertex& b) {
  return bits(a.x) == bits(b.x) && bits(a.y) == bits(b.y) && bits(a.z) == bits(b.z);
}

// One vertex per (face, u, v); repeats (the evaluation stage may run a point twice) must agree.
std::map<Key, gpu::CapturedVertex> distinct(const runtime::TessCapture& capture) {
  std::map<Key, gpu::CapturedVertex> unique;
  std::size_t conflicts = 0;
  for (const gpu::CapturedVertex& v : capture.vertices) {
    auto [it, inserted] = unique.emplace(Key{v.face, bits(v.u), bits(v.v)}, v);
    if (!inserted && !samePosition(it->second, v)) ++conflicts;
  }
  EXPECT_EQ(conflicts, 0u) << "the same (face, u, v) was evaluated to different positions";
  return unique;
}

}  // namespace

runtime::TessCapture captureOnGpu(const Asset& asset, const runtime::PatchMesh& patches,
                                  const runtime::RenderOptions& options) {
  runtime::ValidationLog log;
  runtime::GpuOptions gpu;
  gpu.validation = true;
  gpu.log = &log;
  // Enough for every face at the largest level, twice over.
  const uint32_t capacity = static_cast<uint32_t>(patches.acc.patches.size()) * 66u * 66u * 2u;
  runtime::TessCapture capture = runtime::captureTessellation(asset, patches, options, gpu, capacity);
  for (const std::string& m : log.messages) ADD_FAILURE() << m;
  EXPECT_LE(capture.written, capacity) << "capture buffer too small";
  EXPECT_GT(capture.written, 0u) << "the evaluation stage wrote nothing";
  return capture;
}

GpuCpuReport compareWithCpu(const Asset& asset, const runtime::PatchMesh& patches,
                            const runtime::TessCapture& capture, double tolerance, bool displaced,
                            const MorphBlend* morph) {
  GpuCpuReport report;
  std::size_t failures = 0;
  for (const auto& [key, v] : distinct(capture)) {
    ++report.vertices;
    const glm::vec3 gpuPosition(v.x, v.y, v.z);
    // On an edge the GPU evaluated at its canonical parameter s, not at the tessellator's w
    // (they differ by the tessellator's rounding, up to 2^-17 on lavapipe): evaluate the CPU
    // at the patch parameter that maps to s.
    float u = v.u, w = v.v;
    if (v.edge >= 0) {
      ++report.edgeVertices;
      const bool reversed = ((patches.acc.patches[v.face].edgeFlags >> v.edge) & 1u) != 0;
      const float along = reversed ? 1.0f - v.s : v.s;
      (v.edge == 0 || v.edge == 2 ? u : w) = along;
    } else {
      EXPECT_EQ(v.s, -1.0f);
    }
    glm::vec3 cpu = evaluate(patches.acc, v.face, u, w).position;
    if (displaced) {
      cpu = morph ? displacedPosition(asset, patches.acc, v.face, u, w, captureDensity(asset, v), *morph)
                  : displacedPosition(asset, patches.acc, v.face, u, w, captureDensity(asset, v));
    } else {
      EXPECT_EQ(v.level, 0u);
    }
    double error = glm::length(glm::dvec3(gpuPosition) - glm::dvec3(cpu)) / double{patches.diagonal};
    if (v.edge >= 0 && !displaced) {
      // The same function of the same canonical parameter as on the GPU.
      const glm::vec3 edge = evaluateEdge(patches.acc, v.face, v.edge, v.s);
      error = std::max(error, glm::length(glm::dvec3(gpuPosition) - glm::dvec3(edge)) / double{patches.diagonal});
    }
    report.maxRelativeError = std::max(report.maxRelativeError, error);
    if (!(error <= tolerance) && failures++ < 10)
      ADD_FAILURE() << "face " << v.face << " (u, v) = (" << v.u << ", " << v.v << ") edge " << v.edge
                    << ": GPU " << v.x << " " << v.y << " " << v.z << " vs CPU " << cpu.x << " "
                    << cpu.y << " " << cpu.z << ", error " << error << " of the diagonal";
  }
  EXPECT_EQ(failures, 0u) << "vertices beyond " << tolerance << " of the diagonal";
  return report;
}

WatertightReport checkWatertight(const Asset& asset, const runtime::TessCapture& capture,
                                 uint32_t expectedSegments) {
  WatertightReport report;
  // Base edge (lower id, higher id) -> face -> vertices strictly inside the edge.
  std::map<std::pair<uint32_t, uint32_t>, std::map<uint32_t, std::vector<gpu::CapturedVertex>>> edges;
  std::map<uint32_t, std::vector<gpu::CapturedVertex>> corners;  // base vertex -> one per face
  for (const auto& [key, v] : distinct(capture)) {
    if (v.edge < 0) continue;
    const auto& quad = asset.base.quads[v.face];
    const bool uEnd = v.u == 0.0f || v.u == 1.0f, vEnd = v.v == 0.0f || v.v == 1.0f;
    if (uEnd && vEnd) {
      const int corner = v.v == 0.0f ? (v.u == 0.0f ? 0 : 1) : (v.u == 0.0f ? 3 : 2);
      corners[quad[static_cast<std::size_t>(corner)]].push_back(v);
      continue;
    }
    const uint32_t a = quad[static_cast<std::size_t>(v.edge)], b = quad[static_cast<std::size_t>((v.edge + 1) % 4)];
    edges[{std::min(a, b), std::max(a, b)}][v.face].push_back(v);
  }

  std::size_t reported = 0;
  for (auto& [edge, sides] : edges) {
    if (sides.size() != 2) {
      ++report.mismatches;
      if (reported++ < 10)
        ADD_FAILURE() << "base edge " << edge.first << "-" << edge.second << " has tessellated vertices from "
                      << sides.size() << " face(s), not 2";
      continue;
    }
    ++report.sharedEdges;
    auto first = sides.begin(), second = std::next(first);
    for (auto* side : {&first->second, &second->second})
      std::sort(side->begin(), side->end(),
                [](const gpu::CapturedVertex& l, const gpu::CapturedVertex& r) { return l.s < r.s; });
    const auto& va = first->second;
    const auto& vb = second->second;
    if (expectedSegments > 0) {
      EXPECT_EQ(va.size() + 1, expectedSegments) << "face " << first->first << " on edge " << edge.first << "-"
                                                 << edge.second;
    }
    if (va.size() != vb.size()) {
      ++report.mismatches;
      if (reported++ < 10)
        ADD_FAILURE() << "base edge " << edge.first << "-" << edge.second << ": face " << first->first << " puts "
                      << va.size() << " vertices on it, face " << second->first << " " << vb.size();
      continue;
    }
    for (std::size_t i = 0; i < va.size(); ++i) {
      ++report.edgeVertexPairs;
      if (samePosition(va[i], vb[i])) continue;
      ++report.mismatches;
      if (reported++ < 10)
        ADD_FAILURE() << "crack on base edge " << edge.first << "-" << edge.second << " vertex " << i << ": face "
                      << va[i].face << " s=" << va[i].s << " (" << va[i].x << ", " << va[i].y << ", " << va[i].z
                      << ") vs face " << vb[i].face << " s=" << vb[i].s << " (" << vb[i].x << ", " << vb[i].y << ", "
                      << vb[i].z << ")";
    }
  }
  for (const auto& [vertex, around] : corners) {
    ++report.cornerVertices;
    for (const gpu::CapturedVertex& v : around) {
      if (samePosition(v, around.front())) continue;
      ++report.mismatches;
      if (reported++ < 10) ADD_FAILURE() << "base vertex " << vertex << " differs between faces";
      break;
    }
  }
  EXPECT_EQ(report.mismatches, 0u);
  return report;
}

std::string describe(const runtime::TessOptions& tess) {
  std::ostringstream s;
  s << (tess.spacing == runtime::TessSpacing::Equal ? "equal" : "fractional-odd");
  if (tess.uniformLevel)
    s << " level " << *tess.uniformLevel;
  else
    s << " screen-space " << tess.pixelsPerSegment << "px";
  return s.str();
}

}  // namespace cubist::test
