// The painted surface's texel points and ray casting (paint_surface.h).
#include "cubist/paint/paint_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <thread>
#include <tuple>

#include <glm/geometric.hpp>

#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"

namespace cubist::paint {
namespace {

QuadMesh baseQuadMesh(const AssetBaseMesh& base) {
  QuadMesh mesh;
  for (const glm::vec3& p : base.positions) mesh.positions.emplace_back(p);
  mesh.quads = base.quads;
  return mesh;
}

// P's point of (face, u, v): the bilinear blend of the face's corners on P. On an edge the
// other corners' weights are exactly 0, so both faces of the edge compute the same sum.
glm::vec3 polycubePoint(const Asset& asset, uint32_t face, float u, float v) {
  const auto& q = asset.base.quads[face];
  const std::vector<glm::vec3>& p = asset.polycube->positions;
  const glm::vec3 low = (1.0f - u) * p[q[0]] + u * p[q[1]];
  const glm::vec3 high = (1.0f - u) * p[q[3]] + u * p[q[2]];
  return (1.0f - v) * low + v * high;
}

// Moller-Trumbore, two-sided: the ray parameter and the barycentrics of b and c.
bool intersectTriangle(const Ray& ray, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float& t,
                       float& beta, float& gamma) {
  const glm::vec3 e1 = b - a, e2 = c - a;
  const glm::vec3 p = glm::cross(ray.direction, e2);
  const float det = glm::dot(e1, p);
  if (std::fabs(det) < 1e-30f) return false;
  const float inv = 1.0f / det;
  const glm::vec3 s = ray.origin - a;
  beta = glm::dot(s, p) * inv;
  if (beta < 0.0f || beta > 1.0f) return false;
  const glm::vec3 qv = glm::cross(s, e1);
  gamma = glm::dot(ray.direction, qv) * inv;
  if (gamma < 0.0f || beta + gamma > 1.0f) return false;
  t = glm::dot(e2, qv) * inv;
  return t > 0.0f;
}

// Where the ray enters the box (slab test), or nothing when it misses it.
std::optional<float> boxEntry(const Ray& ray, const glm::vec3& low, const glm::vec3& high) {
  float enter = 0.0f, leave = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 3; ++k) {
    const float pad = 1e-5f * (high[k] - low[k]) + 1e-7f;
    if (ray.direction[k] == 0.0f) {
      if (ray.origin[k] < low[k] - pad || ray.origin[k] > high[k] + pad) return std::nullopt;
      continue;
    }
    float a = (low[k] - pad - ray.origin[k]) / ray.direction[k], b = (high[k] + pad - ray.origin[k]) / ray.direction[k];
    if (a > b) std::swap(a, b);
    enter = std::max(enter, a);
    leave = std::min(leave, b);
  }
  if (enter > leave) return std::nullopt;
  return enter;
}

}  // namespace

std::vector<bool> hiddenFaces(const Asset& asset, const std::vector<glm::ivec3>& hiddenCells) {
  std::vector<bool> hidden(asset.base.quads.size(), false);
  if (hiddenCells.empty()) return hidden;
  if (!asset.polycube)
    throw InputError("hiding polycube cells needs the asset's polycube (chunk PCUB); give the polycube it was baked from");
  const auto key = [](const glm::ivec3& c) { return std::tuple(c.x, c.y, c.z); };
  std::set<std::tuple<int, int, int>> cells;
  for (const glm::ivec3& c : hiddenCells) cells.insert(key(c));
  for (std::size_t f = 0; f < hidden.size(); ++f)
    hidden[f] = cells.count(key(asset.polycube->squareCell[asset.base.quadSquare[f]])) != 0;
  return hidden;
}

PaintSurface::PaintSurface(const Asset& asset, SurfaceChoice choice, uint32_t resolution)
    : asset_(asset), patches_(buildAccPatches(baseQuadMesh(asset.base))), choice_(choice), resolution_(resolution) {
  CUBIST_ASSERT(resolution >= 1, "a paint resolution of at least 1");
  if (choice.kind != SurfaceKind::Model && !asset.polycube)
    throw InputError("painting on the polycube or a morph needs the asset's polycube (chunk PCUB); give the polycube "
                     "the asset was baked from");
  if (choice.kind == SurfaceKind::Morph && !(choice.morphWeight >= 0.0f && choice.morphWeight <= 1.0f))
    throw InputError("the morph weight is " + std::to_string(choice.morphWeight) + "; give one in [0, 1]");
  const uint32_t faces = uint32_t(asset.base.quads.size()), row = resolution + 1;
  points_.resize(std::size_t(faces) * row * row);
  boxLow_.assign(faces, glm::vec3(std::numeric_limits<float>::max()));
  boxHigh_.assign(faces, glm::vec3(-std::numeric_limits<float>::max()));
  const auto evaluateFaces = [&](uint32_t first, uint32_t step) {
    for (uint32_t f = first; f < faces; f += step)
      for (uint32_t j = 0; j <= resolution; ++j)
        for (uint32_t i = 0; i <= resolution; ++i) {
          const glm::vec3 p = position(f, float(i) / float(resolution), float(j) / float(resolution));
          points_[(std::size_t(f) * row + j) * row + i] = p;
          boxLow_[f] = glm::min(boxLow_[f], p);
          boxHigh_[f] = glm::max(boxHigh_[f], p);
        }
  };
  const uint32_t threads = std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
  std::vector<std::thread> workers;
  for (uint32_t k = 1; k < threads; ++k) workers.emplace_back(evaluateFaces, k, threads);
  evaluateFaces(0, threads);
  for (std::thread& w : workers) w.join();
  glm::vec3 low(std::numeric_limits<float>::max()), high(-std::numeric_limits<float>::max());
  for (uint32_t f = 0; f < faces; ++f) {
    low = glm::min(low, boxLow_[f]);
    high = glm::max(high, boxHigh_[f]);
  }
  diagonal_ = faces == 0 ? 0.0f : glm::length(high - low);
}

glm::vec3 PaintSurface::position(uint32_t face, float u, float v) const {
  if (choice_.kind == SurfaceKind::Polycube) return polycubePoint(asset_, face, u, v);
  // The finest tile level: the paint's texels are finer than the coarsest tiles.
  const float density = float(displacement_sampling::kCubistTileMaxResolution);
  const glm::vec3 m = asset_.displacement ? displacedPosition(asset_, patches_, face, u, v, density)
                                          : evaluate(patches_, face, u, v).position;
  if (choice_.kind == SurfaceKind::Model) return m;
  const float w = choice_.morphWeight;
  return (1.0f - w) * m + w * polycubePoint(asset_, face, u, v);
}

std::optional<SurfaceHit> PaintSurface::intersect(const Ray& ray, const std::vector<bool>& hidden) const {
  std::vector<std::pair<float, uint32_t>> candidates;
  for (uint32_t f = 0; f < faceCount(); ++f) {
    if (!hidden.empty() && hidden[f]) continue;
    if (const std::optional<float> enter = boxEntry(ray, boxLow_[f], boxHigh_[f])) candidates.emplace_back(*enter, f);
  }
  std::sort(candidates.begin(), candidates.end());
  std::optional<SurfaceHit> best;
  const float r = float(resolution_);
  for (const auto& [enter, f] : candidates) {
    if (best && enter > best->t) break;
    for (uint32_t j = 0; j < resolution_; ++j)
      for (uint32_t i = 0; i < resolution_; ++i) {
        const glm::vec3 &p00 = texelPoint(f, i, j), &p10 = texelPoint(f, i + 1, j), &p01 = texelPoint(f, i, j + 1),
                        &p11 = texelPoint(f, i + 1, j + 1);
        float t = 0.0f, b = 0.0f, c = 0.0f;
        if (intersectTriangle(ray, p00, p10, p11, t, b, c) && (!best || t < best->t))
          best = SurfaceHit{f, (float(i) + b + c) / r, (float(j) + c) / r, t, ray.origin + t * ray.direction};
        if (intersectTriangle(ray, p00, p11, p01, t, b, c) && (!best || t < best->t))
          best = SurfaceHit{f, (float(i) + b) / r, (float(j) + b + c) / r, t, ray.origin + t * ray.direction};
      }
  }
  return best;
}

glm::vec3 PaintSurface::nearestTexelPoint(const glm::vec3& p, const std::vector<bool>& hidden) const {
  std::vector<std::pair<float, uint32_t>> faces;
  for (uint32_t f = 0; f < faceCount(); ++f) {
    if (!hidden.empty() && hidden[f]) continue;
    faces.emplace_back(glm::length(glm::max(glm::max(boxLow_[f] - p, p - boxHigh_[f]), glm::vec3(0.0f))), f);
  }
  std::sort(faces.begin(), faces.end());
  float best = std::numeric_limits<float>::infinity();
  glm::vec3 nearest = p;
  for (const auto& [distance, f] : faces) {
    if (distance > best) break;
    for (uint32_t j = 0; j <= resolution_; ++j)
      for (uint32_t i = 0; i <= resolution_; ++i)
        if (const float d = glm::length(texelPoint(f, i, j) - p); d < best) {
          best = d;
          nearest = texelPoint(f, i, j);
        }
  }
  return nearest;
}

}  // namespace cubist::paint
