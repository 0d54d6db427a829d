#include "patch_mesh.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"
#include "cubist/engine/patch_eval.h"

namespace cubist::runtime {
namespace {

QuadMesh quadMeshOf(const AssetBaseMesh& base) {
  if (base.quads.empty()) throw InputError("asset has no base quads; nothing to draw");
  if (base.quadSquare.size() != base.quads.size())
    throw InputError("asset base mesh has " + std::to_string(base.quads.size()) + " quads but " +
                     std::to_string(base.quadSquare.size()) + " quad-to-square entries");
  QuadMesh mesh;
  mesh.positions.reserve(base.positions.size());
  for (std::size_t v = 0; v < base.positions.size(); ++v) {
    const glm::vec3& p = base.positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError("asset base vertex " + std::to_string(v) + " has a non-finite position");
    mesh.positions.emplace_back(p);
  }
  mesh.quads = base.quads;
  return mesh;
}

void appendList(const AccPatches& acc, const AssetBaseMesh& base, const std::vector<AssetPatchBounds>& bounds,
                AccPatchKind kind, PatchList& list, std::vector<glm::vec3>& points, std::vector<gpu::PatchRecord>& records) {
  list.firstRecord = static_cast<uint32_t>(records.size());
  list.firstPoint = static_cast<uint32_t>(points.size());
  list.pointsPerPatch = kind == AccPatchKind::Regular ? kAccRegularPointCount : kAccGregoryPointCount;
  for (uint32_t face = 0; face < acc.patches.size(); ++face) {
    const AccPatch& patch = acc.patches[face];
    if (patch.kind != kind) continue;
    CUBIST_ASSERT(patch.pointCount == list.pointsPerPatch, "ACC patch point count matches its kind");
    const float* p = acc.controlPoints.data() + patch.firstFloat;
    for (uint32_t i = 0; i < patch.pointCount; ++i) points.emplace_back(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    uint32_t irregular = 0;
    for (uint32_t v : base.quads[face]) irregular += acc.valences[v] != 4 ? 1u : 0u;
    gpu::PatchRecord record{};
    record.face = face;
    record.kindFlags = patch.edgeFlags | (kind == AccPatchKind::Gregory ? CUBIST_RECORD_GREGORY : 0u);
    record.square = base.quadSquare[face];
    record.irregular = irregular;
    if (!bounds.empty()) {
      const AssetPatchBounds& b = bounds[face];
      record.kindFlags |= CUBIST_RECORD_BOUNDS;
      record.displacementMin = glm::vec4(b.displacementMin, 0.0f);
      record.displacementMax = glm::vec4(b.displacementMax, 0.0f);
      record.bareCone = b.bareCone;
      record.displacedCone = b.displacedCone;
    } else {
      record.bareCone = record.displacedCone = glm::vec4(0.0f, 0.0f, 1.0f, 2.0f);
    }
    records.push_back(record);
    ++list.count;
  }
}

}  // namespace

PatchMesh buildPatchMesh(const Asset& asset) {
  PatchMesh mesh;
  mesh.acc = buildAccPatches(quadMeshOf(asset.base));
  appendList(mesh.acc, asset.base, asset.patchBounds, AccPatchKind::Regular, mesh.regular, mesh.points, mesh.records);
  appendList(mesh.acc, asset.base, asset.patchBounds, AccPatchKind::Gregory, mesh.gregory, mesh.points, mesh.records);
  mesh.hasBounds = !asset.patchBounds.empty();
  namespace pe = patch_eval;
  mesh.geometry.resize(mesh.records.size());
  for (std::size_t r = 0; r < mesh.records.size(); ++r) {
    const AccPatch& patch = mesh.acc.patches[mesh.records[r].face];
    const float* p = mesh.acc.controlPoints.data() + patch.firstFloat;
    pe::vec3 cp[kAccGregoryPointCount];
    for (uint32_t i = 0; i < kAccGregoryPointCount; ++i)
      cp[i] = i < patch.pointCount ? pe::vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]) : pe::vec3(0.0f);
    PatchMesh::RecordGeometry& g = mesh.geometry[r];
    g.lo = g.hi = cp[0];
    for (uint32_t i = 1; i < patch.pointCount; ++i) {
      g.lo = glm::min(g.lo, cp[i]);
      g.hi = glm::max(g.hi, cp[i]);
    }
    for (int edge = 0; edge < 4; ++edge) {
      pe::vec3 p0, p1, p2, p3;
      pe::cubistEdgeControlPoints(static_cast<pe::uint>(patch.kind), edge, cp, p0, p1, p2, p3);
      const bool reversed = pe::cubistEdgeReversed(patch.edgeFlags, edge);
      const std::size_t at = 4 * std::size_t(edge);
      g.edges[at] = reversed ? p3 : p0;
      g.edges[at + 1] = reversed ? p2 : p1;
      g.edges[at + 2] = reversed ? p1 : p2;
      g.edges[at + 3] = reversed ? p0 : p3;
    }
  }

  for (uint32_t valence : mesh.acc.valences) {
    if (valence == 0) continue;
    if (mesh.valenceHistogram.size() <= valence) mesh.valenceHistogram.resize(valence + 1, 0);
    ++mesh.valenceHistogram[valence];
  }
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : mesh.points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  mesh.center = 0.5f * (lo + hi);
  float radius = 0.0f;
  for (const glm::vec3& p : mesh.points) radius = std::max(radius, glm::length(p - mesh.center));
  mesh.radius = radius > 0.0f ? radius : 1.0f;
  glm::vec3 blo(INFINITY), bhi(-INFINITY);
  for (const glm::vec3& p : asset.base.positions) {
    blo = glm::min(blo, p);
    bhi = glm::max(bhi, p);
  }
  float diagonal = glm::length(bhi - blo);
  mesh.diagonal = diagonal > 0.0f ? diagonal : 1.0f;
  return mesh;
}

uint32_t effectiveSegments(float level, TessSpacing spacing) {
  if (spacing == TessSpacing::Equal) return static_cast<uint32_t>(std::ceil(std::clamp(level, 1.0f, 64.0f)));
  // fractional_odd_spacing: clamped to [1, 63], then the next odd integer.
  float clamped = std::clamp(level, 1.0f, 63.0f);
  uint32_t n = static_cast<uint32_t>(std::ceil(clamped));
  return n % 2 == 1 ? n : n + 1;
}

uint32_t estimatedVertices(const std::array<float, 4>& levels, TessSpacing spacing) {
  // Inner 0 runs along u (edges 0 and 2), inner 1 along v (edges 1 and 3), as patch.tesc.
  const bool framed = std::max({levels[0], levels[1], levels[2], levels[3]}) > 1.0f;
  const bool odd = spacing == TessSpacing::FractionalOdd;
  uint32_t inner0 = effectiveSegments(gpu::cubistInnerLevel(std::max(levels[0], levels[2]), framed, odd), spacing);
  uint32_t inner1 = effectiveSegments(gpu::cubistInnerLevel(std::max(levels[1], levels[3]), framed, odd), spacing);
  // The interior grid plus the outer ring; an upper bound on the distinct domain points.
  uint32_t outer = 0;
  for (float level : levels) outer += effectiveSegments(level, spacing);
  return (inner0 + 1) * (inner1 + 1) + outer;
}

std::array<float, 4> edgeLevels(const PatchMesh& mesh, uint32_t recordIndex, const gpu::PatchConstants& constants) {
  const PatchMesh::RecordGeometry& g = mesh.geometry[recordIndex];
  std::array<float, 4> levels{};
  for (std::size_t edge = 0; edge < 4; ++edge)
    levels[edge] = gpu::cubistEdgeLevel(constants.viewProjection, g.edges[4 * edge], g.edges[4 * edge + 1],
                                        g.edges[4 * edge + 2], g.edges[4 * edge + 3], constants.tess);
  return levels;
}

bool patchCulled(const PatchMesh& mesh, uint32_t recordIndex, const gpu::PatchConstants& constants) {
  if ((constants.list.w & CUBIST_PATCH_FLAG_CULL) == 0u) return false;
  const PatchMesh::RecordGeometry& g = mesh.geometry[recordIndex];
  return gpu::cubistPatchCulled(constants, mesh.records[recordIndex], g.lo, g.hi);
}

std::vector<DrawRange> planDraws(std::span<const uint32_t> vertexCounts, uint32_t budget,
                                 std::span<const uint32_t> unculledCounts) {
  CUBIST_ASSERT(unculledCounts.empty() || unculledCounts.size() == vertexCounts.size(), "one unculled count a patch");
  std::vector<DrawRange> ranges;
  DrawRange current;
  uint64_t unculled = 0;
  for (uint32_t i = 0; i < vertexCounts.size(); ++i) {
    const uint32_t ifDrawn = unculledCounts.empty() ? vertexCounts[i] : unculledCounts[i];
    if (current.count > 0 &&
        (current.estimatedVertices + vertexCounts[i] > budget || unculled + ifDrawn > kDrawVertexLimit)) {
      ranges.push_back(current);
      current = DrawRange{i, 0, 0};
      unculled = 0;
    }
    ++current.count;
    current.estimatedVertices += vertexCounts[i];
    unculled += ifDrawn;
  }
  if (current.count > 0) ranges.push_back(current);
  return ranges;
}

ListPlan planListDraws(const PatchMesh& mesh, const PatchList& list, const gpu::PatchConstants& constants,
                       TessSpacing spacing, uint32_t budget) {
  ListPlan plan;
  std::vector<uint32_t> counts(list.count), unculled(list.count);
  const float uniform = constants.tess.x;
  const std::array<float, 4> uniformLevels{uniform, uniform, uniform, uniform};
  for (uint32_t i = 0; i < list.count; ++i) {
    const uint32_t record = list.firstRecord + i;
    const std::array<float, 4> levels = uniform > 0.0f ? uniformLevels : edgeLevels(mesh, record, constants);
    unculled[i] = estimatedVertices(levels, spacing);
    const bool culled = patchCulled(mesh, record, constants);
    counts[i] = culled ? 0u : unculled[i];
    plan.culled += culled ? 1u : 0u;
    if (!culled) plan.largestLevel = std::max({plan.largestLevel, levels[0], levels[1], levels[2], levels[3]});
  }
  plan.ranges = planDraws(counts, budget, unculled);
  return plan;
}

}  // namespace cubist::runtime
