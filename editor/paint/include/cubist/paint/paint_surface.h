#pragma once
// The surface a brush paints on (docs/design/painting.md): the asset's displaced surface, which
// reconstructs M; the polycube P; or the morph between them at a weight. Each is known at every
// paint texel of every base face, (face, i / R, j / R), so a stamp can measure texels against
// its centre, and a screen ray can be cast against it to give (face, u, v).
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/engine/acc_patches.h"
#include "cubist/engine/asset.h"

namespace cubist::paint {

enum class SurfaceKind : uint32_t {
  Model = 0,     // M: the ACC surface of S_0 plus the asset's displacement (no morph targets)
  Polycube = 1,  // P: each base face's bilinear square on the polycube (chunk PCUB)
  Morph = 2,     // (1 - w) M + w P
};

struct SurfaceChoice {
  SurfaceKind kind = SurfaceKind::Model;
  float morphWeight = 0.5f;  // w, for Morph: 0 is M, 1 is P
};

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // need not be unit
};

struct SurfaceHit {
  uint32_t face = 0;
  float u = 0.0f, v = 0.0f;
  float t = 0.0f;  // along the ray, in units of its direction
  glm::vec3 point{0.0f};
};

// Per base face: whether its polycube cell is hidden (from PCUB's cells). A hidden face is not
// hit by rays and not painted, so what it covers can be reached.
std::vector<bool> hiddenFaces(const Asset& asset, const std::vector<glm::ivec3>& hiddenCells);

class PaintSurface {
public:
  // Evaluates the chosen surface at every texel of a paint resolution `resolution`. Throws
  // InputError when the choice needs P and the asset has no PCUB chunk
  // (attachPolycube in polycube_link.h adds it from the polycube the asset was baked from).
  PaintSurface(const Asset& asset, SurfaceChoice choice, uint32_t resolution);

  uint32_t resolution() const { return resolution_; }
  uint32_t faceCount() const { return uint32_t(boxLow_.size()); }
  const SurfaceChoice& choice() const { return choice_; }
  // Texel (i, j) of `face`: its point on the surface.
  const glm::vec3& texelPoint(uint32_t face, uint32_t i, uint32_t j) const {
    return points_[(std::size_t(face) * (resolution_ + 1) + j) * (resolution_ + 1) + i];
  }
  // The surface at any (u, v) of a face, evaluated exactly as the texels are.
  glm::vec3 position(uint32_t face, float u, float v) const;
  // The box of the face's texel points.
  const glm::vec3& boxLow(uint32_t face) const { return boxLow_[face]; }
  const glm::vec3& boxHigh(uint32_t face) const { return boxHigh_[face]; }
  // The bounding-box diagonal of the whole surface: the unit of a brush's radius.
  float diagonal() const { return diagonal_; }

  // The nearest hit of `ray` (t > 0) with the texel grid's triangles (two per texel cell) of the
  // faces that are not hidden (`hidden` empty: none are).
  std::optional<SurfaceHit> intersect(const Ray& ray, const std::vector<bool>& hidden = {}) const;
  // The texel point nearest to `p` over the faces that are not hidden (a drag's stamps follow
  // the surface through it rather than the chord between two hits).
  glm::vec3 nearestTexelPoint(const glm::vec3& p, const std::vector<bool>& hidden = {}) const;

private:
  const Asset& asset_;
  AccPatches patches_;
  SurfaceChoice choice_;
  uint32_t resolution_;
  std::vector<glm::vec3> points_;
  std::vector<glm::vec3> boxLow_, boxHigh_;
  float diagonal_ = 0.0f;
};

}  // namespace cubist::paint
