#include "cubist/baker/displacement/patch_bounds.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

constexpr glm::vec4 kNoCone{0.0f, 0.0f, 1.0f, 2.0f};

// The smallest cosine between `axis` and any of the vectors.
float leastCosine(const std::vector<glm::vec3>& vectors, const glm::vec3& axis, std::size_t* farthest = nullptr) {
  float least = 2.0f;
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    const float c = glm::dot(vectors[i], axis);
    if (c < least) {
      least = c;
      if (farthest) *farthest = i;
    }
  }
  return least;
}

// The unit normals of the four triangles (both diagonals) of every cell of a grid of points
// (row-major, `side` points a row, counter-clockwise in (u, v)), skipping degenerate ones.
void appendTriangleNormals(const std::vector<glm::vec3>& grid, uint32_t side, float scale,
                           std::vector<glm::vec3>& normals) {
  const float tiny = 1e-12f * scale * scale;
  const auto add = [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float length2 = glm::dot(n, n);
    if (length2 > tiny && std::isfinite(length2)) normals.push_back(n / std::sqrt(length2));
  };
  for (uint32_t j = 0; j + 1 < side; ++j)
    for (uint32_t i = 0; i + 1 < side; ++i) {
      const glm::vec3& p00 = grid[j * side + i];
      const glm::vec3& p10 = grid[j * side + i + 1];
      const glm::vec3& p01 = grid[(j + 1) * side + i];
      const glm::vec3& p11 = grid[(j + 1) * side + i + 1];
      add(p00, p10, p11);
      add(p00, p11, p01);
      add(p00, p10, p01);
      add(p10, p11, p01);
    }
}

}  // namespace

glm::vec4 boundingCone(const std::vector<glm::vec3>& unitVectors, float marginRadians) {
  if (unitVectors.empty()) return kNoCone;
  glm::dvec3 sum(0.0);
  for (const glm::vec3& n : unitVectors) sum += glm::dvec3(n);
  if (glm::length(sum) < 1e-6 * double(unitVectors.size())) return kNoCone;
  glm::vec3 axis = glm::vec3(glm::normalize(sum));
  glm::vec3 best = axis;
  float bestCosine = leastCosine(unitVectors, axis);
  // Badoiu-Clarkson steps towards the farthest vector: the mean leans towards where the
  // vectors are dense, the smallest enclosing cone's axis does not.
  for (int k = 1; k <= 48; ++k) {
    std::size_t far = 0;
    leastCosine(unitVectors, axis, &far);
    const glm::vec3 moved = axis + (unitVectors[far] - axis) / float(k + 1);
    if (glm::length(moved) < 1e-6f) break;
    axis = glm::normalize(moved);
    const float c = leastCosine(unitVectors, axis);
    if (c > bestCosine) {
      bestCosine = c;
      best = axis;
    }
  }
  const float half = std::acos(std::clamp(bestCosine, -1.0f, 1.0f)) + marginRadians;
  if (half >= 0.5f * 3.14159265f) return kNoCone;
  return glm::vec4(best, std::sin(half));
}

std::vector<AssetPatchBounds> computePatchBounds(const Asset& asset, const AccPatches& patches,
                                                 const PatchBoundsOptions& options) {
  namespace ds = displacement_sampling;
  CUBIST_ASSERT(patches.patches.size() == asset.base.quads.size(), "patches are built from the asset's base mesh");
  const float margin = options.marginDegrees * 3.14159265f / 180.0f;
  const std::size_t faces = asset.base.quads.size();
  std::vector<AssetPatchBounds> bounds(faces);
#pragma omp parallel for schedule(dynamic, 4)
  for (std::size_t fi = 0; fi < faces; ++fi) {
    const uint32_t face = uint32_t(fi);
    AssetPatchBounds& b = bounds[face];
    std::vector<glm::vec3> grid, normals;

    // The bare ACC surface.
    const uint32_t n = std::max(options.bareCells, 1u);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (uint32_t j = 0; j <= n; ++j)
      for (uint32_t i = 0; i <= n; ++i) {
        const AccSample s = evaluate(patches, face, float(i) / float(n), float(j) / float(n));
        grid.push_back(s.position);
        normals.push_back(s.normal);
        lo = glm::min(lo, s.position);
        hi = glm::max(hi, s.position);
      }
    const float scale = std::max(glm::length(hi - lo), 1e-20f);
    appendTriangleNormals(grid, n + 1, scale, normals);
    b.bareCone = boundingCone(normals, margin);
    if (!asset.displacement) continue;

    // The displacement's box, over every stored texel of every level.
    const AssetDisplacement& d = *asset.displacement;
    const ds::CubistTile tile = d.tile(face);
    const uint32_t channels = d.displacement.channels;
    glm::vec3 dlo(INFINITY), dhi(-INFINITY);
    for (uint32_t m = 0; m < tile.levels; ++m) {
      const uint32_t r = tile.size >> m;
      for (uint32_t j = 0; j <= r; ++j)
        for (uint32_t i = 0; i <= r; ++i) {
          glm::vec3 value(0.0f);
          for (uint32_t c = 0; c < channels; ++c) value[c] = tileValue(d.displacement, tile, face, m, i, j, c);
          if (d.mode == DisplacementMode::Normal) value = glm::vec3(std::fabs(value.x));
          dlo = glm::min(dlo, value);
          dhi = glm::max(dhi, value);
        }
    }
    if (d.mode == DisplacementMode::Normal) dlo = -dhi;
    b.displacementMin = dlo;
    b.displacementMax = dhi;

    // The displaced surface as uniform tessellations draw it: n segments a side at density n
    // (so each n samples the tile level the runtime samples there), for every n up to 8 and
    // then more sparsely up to twice the tile's resolution, past which the finest level is
    // only sampled more finely.
    normals.clear();
    const uint32_t finest = std::min(std::max(8u, 2 * tile.size), std::max(options.maxDisplacedCells, 1u));
    for (uint32_t cells = 1; cells <= finest; cells = cells < 8 ? cells + 1 : cells + cells / 2) {
      grid.clear();
      for (uint32_t j = 0; j <= cells; ++j)
        for (uint32_t i = 0; i <= cells; ++i) {
          const float u = float(i) / float(cells), v = float(j) / float(cells);
          grid.push_back(displacedPosition(asset, patches, face, u, v, float(cells)));
          if (cells == finest) normals.push_back(glm::normalize(displacedNormal(asset, patches, face, u, v, float(cells))));
        }
      appendTriangleNormals(grid, cells + 1, scale, normals);
    }
    b.displacedCone = boundingCone(normals, margin);
  }
  return bounds;
}

}  // namespace cubist
