// The CPU side of paint_sampling.h: which texels hold one point, and sampling.
#include "cubist/engine/paint_sampling.h"

#include <map>
#include <utility>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// Texel (i, j) of a face at parameter t (0..R) along edge k, read from corner k to corner k + 1
// (edge 0: v = 0, 1: u = 1, 2: v = 1, 3: u = 0; patch_eval.h).
std::pair<uint32_t, uint32_t> edgeTexel(int edge, uint32_t t, uint32_t r) {
  switch (edge) {
    case 0: return {t, 0};
    case 1: return {r, t};
    case 2: return {r - t, r};
    default: return {0, r - t};
  }
}

}  // namespace

std::vector<uint32_t> paintTexelOwners(const AssetBaseMesh& base, uint32_t resolution) {
  namespace ps = paint_sampling;
  const uint32_t r = resolution;
  const uint32_t perFace = (r + 1) * (r + 1);
  std::vector<uint32_t> owner(base.quads.size() * perFace);
  for (std::size_t t = 0; t < owner.size(); ++t) owner[t] = uint32_t(t);
  // The first face (in order) to hold each edge and each vertex owns its texels.
  std::map<std::pair<uint32_t, uint32_t>, std::pair<uint32_t, int>> edgeOwner;
  std::map<uint32_t, uint32_t> vertexOwner;  // vertex -> global texel index
  const uint32_t cornerTexel[4] = {ps::cubistPaintTexelIndex(r, 0, 0), ps::cubistPaintTexelIndex(r, r, 0),
                                   ps::cubistPaintTexelIndex(r, r, r), ps::cubistPaintTexelIndex(r, 0, r)};
  for (uint32_t f = 0; f < base.quads.size(); ++f) {
    const auto& q = base.quads[f];
    for (int k = 0; k < 4; ++k) {
      const uint32_t here = f * perFace + cornerTexel[k];
      const auto [it, first] = vertexOwner.emplace(q[std::size_t(k)], here);
      owner[here] = it->second;
    }
    for (int k = 0; k < 4; ++k) {
      const uint32_t a = q[std::size_t(k)], b = q[std::size_t((k + 1) % 4)];
      if (a == b) continue;  // not a quad the reader lets through; no shared edge to name
      const auto [it, first] = edgeOwner.emplace(std::pair(std::min(a, b), std::max(a, b)), std::pair(f, k));
      if (first) continue;
      const auto [g, edge] = it->second;
      const bool same = base.quads[g][std::size_t(edge)] == a;  // both read the edge from a to b
      for (uint32_t t = 1; t < r; ++t) {
        const auto [i, j] = edgeTexel(k, t, r);
        const auto [gi, gj] = edgeTexel(edge, same ? t : r - t, r);
        owner[f * perFace + ps::cubistPaintTexelIndex(r, i, j)] = g * perFace + ps::cubistPaintTexelIndex(r, gi, gj);
      }
    }
  }
  return owner;
}

uint32_t paintWord(const AssetPaint& paint, uint32_t face, uint32_t i, uint32_t j) {
  CUBIST_ASSERT(face < paint.faceOffset.size() && i <= paint.resolution && j <= paint.resolution,
                "paint texels are addressed inside the faces");
  const uint32_t offset = paint.faceOffset[face];
  if (offset == paint_sampling::kCubistNoPaint) return 0;
  return paint.texels[offset + paint_sampling::cubistPaintTexelIndex(paint.resolution, i, j)];
}

glm::vec4 samplePaint(const AssetPaint& paint, uint32_t face, float u, float v) {
  namespace ps = paint_sampling;
  const ps::CubistPaintAxis x = ps::cubistPaintAxis(u, paint.resolution);
  const ps::CubistPaintAxis y = ps::cubistPaintAxis(v, paint.resolution);
  const auto texel = [&](uint32_t i, uint32_t j) { return ps::cubistPremultipliedPaint(paintWord(paint, face, i, j)); };
  return ps::cubistBlendPaint(texel(x.k, y.k), texel(x.k + 1, y.k), texel(x.k, y.k + 1), texel(x.k + 1, y.k + 1), x.f,
                              y.f);
}

}  // namespace cubist
