// Displacement texels: at each texel the ACC point and phi, the map's point of M (vector
// mode), or the height along the ACC normal of an Embree ray's hit near phi (normal mode)
// (displacement.h).
#include "cubist/baker/displacement/displacement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "cubist/baker/common/surface_query.h"
#include "cubist/engine/error.h"

namespace cubist {
namespace {

// M's area-weighted vertex normals, and their blend at a point of a triangle.
std::vector<glm::dvec3> vertexNormals(const TriangleMesh& mesh) {
  std::vector<glm::dvec3> normals(mesh.positions.size(), glm::dvec3(0.0));
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 n = glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (uint32_t v : t) normals[v] += n;
  }
  for (glm::dvec3& n : normals) {
    const double len = glm::length(n);
    n = len > 0.0 ? n / len : glm::dvec3(0.0, 0.0, 1.0);
  }
  return normals;
}

glm::dvec3 interpolatedNormal(const TriangleMesh& mesh, const std::vector<glm::dvec3>& normals, uint32_t triangle,
                              const glm::dvec3& barycentric) {
  const auto& t = mesh.triangles[triangle];
  const glm::dvec3 n = barycentric.x * normals[t[0]] + barycentric.y * normals[t[1]] + barycentric.z * normals[t[2]];
  const double len = glm::length(n);
  return len > 0.0 ? n / len : normals[t[0]];
}

// phi at (face, u, v) with its triangle and barycentric weights on M.
struct PhiSample {
  glm::dvec3 point;
  uint32_t triangle;
  glm::dvec3 barycentric;
};

class PhiLookup {
public:
  PhiLookup(const TriangleMesh& mesh, const SurfaceQuery& query, const GridSurface& grid,
            const MapSamples& map)
      : mesh_(mesh), query_(query), grid_(grid), map_(map), r_(uint32_t(grid.resolution)) {}

  // Grid vertex (i, j) of base face f, i, j = 0..r.
  uint32_t vertex(uint32_t f, uint32_t i, uint32_t j) const {
    const uint32_t qi = std::min(i, r_ - 1), qj = std::min(j, r_ - 1);
    const auto& quad = grid_.domain.quads[(std::size_t(f) * r_ + qj) * r_ + qi];
    const int corner = i > qi ? (j > qj ? 2 : 1) : (j > qj ? 3 : 0);
    return quad[std::size_t(corner)];
  }

  // Texel (i, j) of a tile of resolution R.
  PhiSample at(uint32_t f, uint32_t i, uint32_t j, uint32_t R) const {
    if (R == r_) {
      const uint32_t g = vertex(f, i, j);
      const uint32_t tri = map_.meshTriangle[g];
      const auto& t = mesh_.triangles[tri];
      const glm::dvec3 b = closestPointBarycentric(map_.position[g], mesh_.positions[t[0]],
                                                   mesh_.positions[t[1]], mesh_.positions[t[2]]);
      return {map_.position[g], tri, b};
    }
    // Bilinear in the grid, then the closest point of M.
    const double x = double(i) * r_ / R, y = double(j) * r_ / R;
    const uint32_t i0 = std::min(uint32_t(x), r_ - 1), j0 = std::min(uint32_t(y), r_ - 1);
    const double fx = x - i0, fy = y - j0;
    const glm::dvec3 p =
        (1 - fy) * ((1 - fx) * map_.position[vertex(f, i0, j0)] + fx * map_.position[vertex(f, i0 + 1, j0)]) +
        fy * ((1 - fx) * map_.position[vertex(f, i0, j0 + 1)] + fx * map_.position[vertex(f, i0 + 1, j0 + 1)]);
    const std::optional<SurfacePoint> c = query_.closestPoint(p);
    CUBIST_ASSERT(c.has_value(), "M is not empty");
    return {c->point, c->triangle, c->barycentric};
  }

private:
  const TriangleMesh& mesh_;
  const SurfaceQuery& query_;
  const GridSurface& grid_;
  const MapSamples& map_;
  uint32_t r_;
};

// The local texel spacing on M: the mean distance between neighbouring phi samples of a tile.
double texelSpacing(const std::vector<PhiSample>& phis, uint32_t R) {
  double spacing = 0.0;
  for (uint32_t j = 0; j <= R; ++j)
    for (uint32_t i = 0; i < R; ++i)
      spacing += glm::distance(phis[j * (R + 1) + i].point, phis[j * (R + 1) + i + 1].point) +
                 glm::distance(phis[i * (R + 1) + j].point, phis[(i + 1) * (R + 1) + j].point);
  return spacing / double(2 * R * (R + 1));
}

// Where a texel's displacement lands on M.
struct TexelTarget {
  glm::dvec3 point;
  bool fallback;  // phi itself: no ray hit near enough to it
};

// The ray hit from the ACC point `p` along +-n nearest to phi, if it lies near enough.
TexelTarget texelTarget(const glm::dvec3& p, const glm::dvec3& n, const PhiSample& target, double spacing,
                        const SurfaceQuery& meshQuery, const DisplacementOptions& options) {
  const double offset = glm::distance(p, target.point);
  const double accept = options.acceptSpacings * spacing + options.acceptOffsetShare * offset;
  const double reach = 2.0 * (accept + offset);
  std::optional<RayHit> best;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (const double sign : {1.0, -1.0}) {
    const std::optional<RayHit> hit = meshQuery.intersect(p, sign * n, 0.0, reach);
    if (!hit) continue;
    const double d = glm::distance(hit->point, target.point);
    if (d < bestDistance) {
      bestDistance = d;
      best = hit;
    }
  }
  if (best && bestDistance <= accept) return {best->point, false};
  return {target.point, true};
}

void checkBakeInputs(const QuadMesh& base, const AccPatches& patches, const GridSurface& grid, uint32_t R) {
  const std::size_t faces = base.quads.size();
  CUBIST_ASSERT(R >= 1 && (R & (R - 1)) == 0, "tile size is a power of two");
  CUBIST_ASSERT(patches.patches.size() == faces, "one ACC patch per base face");
  CUBIST_ASSERT(grid.domain.quads.size() == faces * std::size_t(grid.resolution) * grid.resolution,
                "S_n holds resolution^2 quads per base face");
  for (std::size_t f = 0; f < faces; ++f)
    CUBIST_ASSERT(grid.quadBaseFace[f * std::size_t(grid.resolution) * grid.resolution] == f,
                  "S_n's quads are in base-face order");
}

}  // namespace

DisplacementBake bakeDisplacement(const QuadMesh& base, const AccPatches& patches,
                                  const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                                  const GridSurface& grid, const MapSamples& map,
                                  const DisplacementOptions& options) {
  const std::size_t faces = base.quads.size();
  const uint32_t R = options.tileSize == 0 ? uint32_t(grid.resolution) : options.tileSize;
  checkBakeInputs(base, patches, grid, R);
  const bool vectorMode = options.mode == DisplacementMode::Vector;
  const PhiLookup phi(mesh, meshQuery, grid, map);

  DisplacementBake out;
  out.displacement.size = R;
  out.displacement.channels = vectorMode ? 3 : 1;
  const std::size_t perFace = std::size_t(R + 1) * (R + 1);
  out.displacement.data.assign(faces * perFace * out.displacement.channels, 0.0f);
  out.surfaceNormals.size = R;
  out.surfaceNormals.channels = 3;
  out.surfaceNormals.data.assign(faces * perFace * 3, 0.0f);
  const std::vector<glm::dvec3> meshNormals = vertexNormals(mesh);
  out.texels = faces * perFace;

  const auto start = std::chrono::steady_clock::now();
  std::size_t fallbacks = 0;
#pragma omp parallel reduction(+ : fallbacks)
  {
    std::vector<PhiSample> phis(perFace);
    std::vector<AccSample> acc(perFace);
#pragma omp for schedule(dynamic, 1)
    for (std::size_t f = 0; f < faces; ++f) {
      const uint32_t face = uint32_t(f);
      for (uint32_t j = 0; j <= R; ++j)
        for (uint32_t i = 0; i <= R; ++i) {
          const std::size_t k = std::size_t(j) * (R + 1) + i;
          phis[k] = phi.at(face, i, j, R);
          acc[k] = evaluate(patches, face, float(i) / float(R), float(j) / float(R));
        }
      const double spacing = texelSpacing(phis, R);
      for (std::size_t k = 0; k < perFace; ++k) {
        const glm::dvec3 p(acc[k].position), n(acc[k].normal);
        float* d = out.displacement.data.data() + (f * perFace + k) * out.displacement.channels;
        const glm::dvec3 surfaceNormal = interpolatedNormal(mesh, meshNormals, phis[k].triangle, phis[k].barycentric);
        float* sn = out.surfaceNormals.data.data() + (f * perFace + k) * 3;
        sn[0] = float(surfaceNormal.x);
        sn[1] = float(surfaceNormal.y);
        sn[2] = float(surfaceNormal.z);
        if (vectorMode) {
          // phi itself, relative to the float position the runtime evaluates: p + d lands on
          // M where the map puts (u, v).
          const glm::dvec3 delta = phis[k].point - p;
          d[0] = float(delta.x);
          d[1] = float(delta.y);
          d[2] = float(delta.z);
          continue;
        }
        const TexelTarget target = texelTarget(p, n, phis[k], spacing, meshQuery, options);
        if (target.fallback) ++fallbacks;
        d[0] = float(glm::dot(target.point - p, n));
      }
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.fallbackTexels = fallbacks;
  shareTexels(base, out.displacement);
  return out;
}

FaceTiles bakeMapDifference(const QuadMesh& base, const AccPatches& patches,
                            const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                            const GridSurface& grid, const MapSamples& map, uint32_t tileSize) {
  const std::size_t faces = base.quads.size();
  const uint32_t R = tileSize;
  CUBIST_ASSERT(R >= 1 && (R & (R - 1)) == 0, "tile size is a power of two");
  CUBIST_ASSERT(patches.patches.size() == faces, "one ACC patch per base face");
  CUBIST_ASSERT(grid.domain.quads.size() == faces * std::size_t(grid.resolution) * grid.resolution,
                "S_n holds resolution^2 quads per base face");
  const PhiLookup phi(mesh, meshQuery, grid, map);
  FaceTiles out;
  out.size = R;
  out.channels = 3;
  const std::size_t perFace = std::size_t(R + 1) * (R + 1);
  out.data.assign(faces * perFace * 3, 0.0f);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t f = 0; f < faces; ++f) {
    for (uint32_t j = 0; j <= R; ++j)
      for (uint32_t i = 0; i <= R; ++i) {
        const glm::dvec3 target = phi.at(uint32_t(f), i, j, R).point;
        // Relative to the float position the runtime evaluates, as in bakeDisplacement.
        const glm::dvec3 p(evaluate(patches, uint32_t(f), float(i) / float(R), float(j) / float(R)).position);
        const glm::dvec3 delta = target - p;
        float* d = out.at(f, i, j);
        d[0] = float(delta.x);
        d[1] = float(delta.y);
        d[2] = float(delta.z);
      }
  }
  shareTexels(base, out);
  return out;
}

FaceTiles bakeWeightTiles(const QuadMesh& base, const TriangleMesh& mesh, const SurfaceQuery& meshQuery,
                          const GridSurface& grid, const MapSamples& map, const TriangleMesh& painted,
                          const std::vector<float>& paintedWeights, const SurfaceQuery& paintedQuery,
                          uint32_t tileSize, double& farthest) {
  const std::size_t faces = base.quads.size();
  const uint32_t R = tileSize;
  CUBIST_ASSERT(R >= 1 && (R & (R - 1)) == 0, "tile size is a power of two");
  CUBIST_ASSERT(paintedWeights.size() == painted.positions.size(), "one weight per painted vertex");
  const PhiLookup phi(mesh, meshQuery, grid, map);
  FaceTiles out;
  out.size = R;
  out.channels = 1;
  out.data.assign(faces * std::size_t(R + 1) * (R + 1), 0.0f);
  double far = 0.0;
#pragma omp parallel for schedule(dynamic, 1) reduction(max : far)
  for (std::size_t f = 0; f < faces; ++f) {
    for (uint32_t j = 0; j <= R; ++j)
      for (uint32_t i = 0; i <= R; ++i) {
        const glm::dvec3 target = phi.at(uint32_t(f), i, j, R).point;
        const std::optional<SurfacePoint> c = paintedQuery.closestPoint(target);
        CUBIST_ASSERT(c.has_value(), "the painted surface is not empty");
        far = std::max(far, glm::distance(c->point, target));
        const auto& t = painted.triangles[c->triangle];
        const double w = c->barycentric.x * double(paintedWeights[t[0]]) +
                         c->barycentric.y * double(paintedWeights[t[1]]) +
                         c->barycentric.z * double(paintedWeights[t[2]]);
        *out.at(f, i, j) = float(std::clamp(w, 0.0, 1.0));
      }
  }
  farthest = far;
  shareTexels(base, out);
  return out;
}

}  // namespace cubist
