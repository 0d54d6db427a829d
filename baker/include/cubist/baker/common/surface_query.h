#pragma once
// Closest-point and ray queries on a triangle mesh through an Embree 3 BVH.
// Embree builds over float positions; the closest-point callback measures in double on the
// mesh's own positions, so results are exact up to the BVH's conservative culling.
#include <cstdint>
#include <limits>
#include <optional>

#include <glm/vec3.hpp>

#include "cubist/engine/mesh.h"

namespace cubist {

struct SurfacePoint {
  uint32_t triangle = 0;
  glm::dvec3 barycentric{1.0, 0.0, 0.0};  // weights of the triangle's corners 0, 1, 2
  glm::dvec3 point{0.0};
  double distance = 0.0;
};

struct RayHit {
  uint32_t triangle = 0;
  glm::dvec3 barycentric{1.0, 0.0, 0.0};
  glm::dvec3 point{0.0};
  double t = 0.0;                // along the (not necessarily unit) direction
  glm::dvec3 geometricNormal{0.0};  // unit, from the triangle's CCW winding
};

// How much work Embree puts into the BVH: `thorough` (spatial splits) pays off over millions
// of queries on one mesh; `quick` builds several times faster for a surface that is queried
// about as many times as it has triangles.
enum class BvhQuality { thorough, quick };

// Move-only owner of an Embree device and scene built over its own copy of `mesh`.
class SurfaceQuery {
public:
  // Asserts that the mesh is non-empty with finite positions and valid indices (the loaders
  // check those). Throws InputError if Embree cannot start.
  explicit SurfaceQuery(TriangleMesh mesh, BvhQuality quality = BvhQuality::thorough);
  // The same queries on triangulate(quads) (quad q is triangles 2q and 2q + 1), with a BVH over
  // the quads, which builds in a fraction of the time of one over the triangles.
  SurfaceQuery(const QuadMesh& quads, BvhQuality quality);
  ~SurfaceQuery();
  SurfaceQuery(SurfaceQuery&& other) noexcept;
  SurfaceQuery& operator=(SurfaceQuery&& other) noexcept;
  SurfaceQuery(const SurfaceQuery&) = delete;
  SurfaceQuery& operator=(const SurfaceQuery&) = delete;

  // Closest point of the surface to p within maxDistance; nullopt if none is that close.
  std::optional<SurfacePoint> closestPoint(const glm::dvec3& p,
                                           double maxDistance = std::numeric_limits<double>::infinity()) const;

  // First hit of the ray origin + t * direction with tMin <= t <= tMax, either side facing.
  std::optional<RayHit> intersect(const glm::dvec3& origin, const glm::dvec3& direction, double tMin = 0.0,
                                  double tMax = std::numeric_limits<double>::infinity()) const;

  const TriangleMesh& mesh() const { return mesh_; }

private:
  void build(BvhQuality quality, const QuadMesh* quads);
  void release();

  TriangleMesh mesh_;
  void* device_ = nullptr;  // RTCDevice, kept opaque so that users need no Embree headers
  void* scene_ = nullptr;   // RTCScene
  bool quads_ = false;      // Embree's primitive q is mesh_'s triangles 2q and 2q + 1
};

// Exact closest points for a run of nearby query points (one per thread). The previous
// answer is a point of the surface, so its distance to the next query point bounds that
// point's distance: the BVH search starts with that radius instead of an unbounded one, which
// prunes most of the tree. The slack (relative to `scale`, the surface's size) covers the
// float rounding of Embree's query point; the answer is the one an unbounded query gives.
class CoherentClosestPoint {
public:
  CoherentClosestPoint(const SurfaceQuery& query, double scale) : query_(query), slack_(1e-6 * scale) {}
  SurfacePoint operator()(const glm::dvec3& p);
  // An upper bound of p's distance to the surface (the previous answer is on it), without a
  // search: infinite before the first answer.
  double distanceBound(const glm::dvec3& p) const;

private:
  const SurfaceQuery& query_;
  double slack_;
  glm::dvec3 previous_{0.0};
  bool havePrevious_ = false;
};

// Closest point on triangle (a, b, c) to p, as barycentric weights of a, b, c.
glm::dvec3 closestPointBarycentric(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                   const glm::dvec3& c);

}  // namespace cubist
