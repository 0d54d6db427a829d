#include "cubist/baker/common/surface_query.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include "cubist/baker/common/threads.h"
#include "cubist/engine/error.h"
#include "cubist/engine/polycube.h"

namespace cubist {
namespace {

RTCDevice asDevice(void* p) { return static_cast<RTCDevice>(p); }
RTCScene asScene(void* p) { return static_cast<RTCScene>(p); }

void checkDevice(RTCDevice device, const char* what) {
  // Embree only fails here on bad arguments or memory exhaustion; both are bugs of ours
  // given a validated mesh.
  CUBIST_ASSERT(rtcGetDeviceError(device) == RTC_ERROR_NONE, what);
}

struct ClosestState {
  const TriangleMesh* mesh = nullptr;
  bool quads = false;  // Embree's primitive q is triangles 2q and 2q + 1
  SurfacePoint best;
  bool found = false;
};

bool closestPointCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<ClosestState*>(args->userPtr);
  const auto& pos = state->mesh->positions;
  const glm::dvec3 p(args->query->x, args->query->y, args->query->z);
  bool closer = false;
  const uint32_t first = state->quads ? 2 * args->primID : args->primID;
  for (uint32_t t = first; t < first + (state->quads ? 2u : 1u); ++t) {
    const auto& tri = state->mesh->triangles[t];
    const glm::dvec3 a = pos[tri[0]], b = pos[tri[1]], c = pos[tri[2]];
    const glm::dvec3 w = closestPointBarycentric(p, a, b, c);
    const glm::dvec3 q = w.x * a + w.y * b + w.z * c;
    const double d = glm::length(q - p);
    if (state->found && d >= state->best.distance) continue;
    state->best = {t, w, q, d};
    state->found = closer = true;
  }
  if (!closer) return false;
  // Shrink the search ball; round up so that float rounding never culls an equally close
  // triangle.
  args->query->radius =
      std::nextafter(static_cast<float>(state->best.distance), std::numeric_limits<float>::infinity());
  return true;
}

}  // namespace

glm::dvec3 closestPointBarycentric(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                   const glm::dvec3& c) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, 5.1.5).
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1.0, 0.0, 0.0};
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {0.0, 1.0, 0.0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    return {1.0 - t, t, 0.0};
  }
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {0.0, 0.0, 1.0};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    return {1.0 - t, 0.0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0.0, 1.0 - t, t};
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) return {1.0, 0.0, 0.0};  // degenerate triangle: every region test failed
  return {va / sum, vb / sum, vc / sum};
}

SurfaceQuery::SurfaceQuery(TriangleMesh mesh, BvhQuality quality) : mesh_(std::move(mesh)) {
  build(quality, nullptr);
}

SurfaceQuery::SurfaceQuery(const QuadMesh& quads, BvhQuality quality) : mesh_(triangulate(quads)), quads_(true) {
  build(quality, &quads);
}

void SurfaceQuery::build(BvhQuality quality, const QuadMesh* quads) {
  CUBIST_ASSERT(!mesh_.triangles.empty(), "SurfaceQuery over an empty mesh");
  for (const glm::dvec3& p : mesh_.positions)
    CUBIST_ASSERT(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "non-finite mesh position");
  // Embree's builders run on their own (TBB) threads, not OpenMP's: cap them as well.
  const std::string config = bakeThreads() > 0 ? "threads=" + std::to_string(bakeThreads()) : std::string();
  RTCDevice device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!device)
    throw InputError("Embree could not start (error " + std::to_string(rtcGetDeviceError(nullptr)) +
                     "); check that the machine supports SSE2 and has memory free");
  device_ = device;
  RTCScene scene = rtcNewScene(device);
  scene_ = scene;
  rtcSetSceneBuildQuality(scene, quality == BvhQuality::thorough ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_LOW);
  RTCGeometry geometry = rtcNewGeometry(device, quads ? RTC_GEOMETRY_TYPE_QUAD : RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh_.positions.size()));
  const std::size_t corners = quads ? 4 : 3;
  const std::size_t primitives = quads ? quads->quads.size() : mesh_.triangles.size();
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                                 quads ? RTC_FORMAT_UINT4 : RTC_FORMAT_UINT3,
                                                                 corners * sizeof(unsigned), primitives));
  checkDevice(device, "Embree could not allocate the mesh buffers");
  for (std::size_t i = 0; i < mesh_.positions.size(); ++i)
    for (int d = 0; d < 3; ++d) vertices[3 * i + static_cast<std::size_t>(d)] = static_cast<float>(mesh_.positions[i][d]);
  for (std::size_t i = 0; i < primitives; ++i)
    for (std::size_t d = 0; d < corners; ++d) {
      // Embree splits quad (e0, e1, e2, e3) into (e0, e1, e3) and (e2, e3, e1); starting it at
      // q1 makes those triangulate()'s (q0, q1, q2) and (q0, q2, q3), so rays hit the surface
      // the closest points measure.
      const uint32_t v = quads ? quads->quads[i][(d + 1) % 4] : mesh_.triangles[i][d];
      CUBIST_ASSERT(v < mesh_.positions.size(), "triangle index out of range");
      indices[corners * i + d] = v;
    }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  checkDevice(device, "Embree could not build the scene");
}

SurfaceQuery::~SurfaceQuery() { release(); }

SurfaceQuery::SurfaceQuery(SurfaceQuery&& other) noexcept
    : mesh_(std::move(other.mesh_)),
      device_(std::exchange(other.device_, nullptr)),
      scene_(std::exchange(other.scene_, nullptr)),
      quads_(other.quads_) {}

SurfaceQuery& SurfaceQuery::operator=(SurfaceQuery&& other) noexcept {
  if (this != &other) {
    release();
    mesh_ = std::move(other.mesh_);
    device_ = std::exchange(other.device_, nullptr);
    scene_ = std::exchange(other.scene_, nullptr);
    quads_ = other.quads_;
  }
  return *this;
}

void SurfaceQuery::release() {
  if (scene_) rtcReleaseScene(asScene(scene_));
  if (device_) rtcReleaseDevice(asDevice(device_));
  scene_ = device_ = nullptr;
}

std::optional<SurfacePoint> SurfaceQuery::closestPoint(const glm::dvec3& p, double maxDistance) const {
  CUBIST_ASSERT(scene_, "query on a moved-from SurfaceQuery");
  RTCPointQuery query;
  query.x = static_cast<float>(p.x);
  query.y = static_cast<float>(p.y);
  query.z = static_cast<float>(p.z);
  query.time = 0.0f;
  query.radius = std::isfinite(maxDistance) ? std::nextafter(static_cast<float>(maxDistance), INFINITY) : INFINITY;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  ClosestState state{&mesh_, quads_, {}, false};
  rtcPointQuery(asScene(scene_), &query, &context, closestPointCallback, &state);
  checkDevice(asDevice(device_), "Embree point query failed");
  // The callback measured from the float-rounded query point; re-measure from p exactly.
  if (!state.found) return std::nullopt;
  const auto& tri = mesh_.triangles[state.best.triangle];
  state.best.barycentric = closestPointBarycentric(p, mesh_.positions[tri[0]], mesh_.positions[tri[1]],
                                                   mesh_.positions[tri[2]]);
  const glm::dvec3& w = state.best.barycentric;
  state.best.point = w.x * mesh_.positions[tri[0]] + w.y * mesh_.positions[tri[1]] + w.z * mesh_.positions[tri[2]];
  state.best.distance = glm::length(state.best.point - p);
  if (state.best.distance > maxDistance) return std::nullopt;
  return state.best;
}

SurfacePoint CoherentClosestPoint::operator()(const glm::dvec3& p) {
  std::optional<SurfacePoint> found;
  if (havePrevious_) found = query_.closestPoint(p, glm::distance(p, previous_) + slack_);
  if (!found) found = query_.closestPoint(p);
  CUBIST_ASSERT(found.has_value(), "an unbounded query always finds a point");
  previous_ = found->point;
  havePrevious_ = true;
  return *found;
}

double CoherentClosestPoint::distanceBound(const glm::dvec3& p) const {
  return havePrevious_ ? glm::distance(p, previous_) : std::numeric_limits<double>::infinity();
}

std::optional<RayHit> SurfaceQuery::intersect(const glm::dvec3& origin, const glm::dvec3& direction, double tMin,
                                              double tMax) const {
  CUBIST_ASSERT(scene_, "query on a moved-from SurfaceQuery");
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x);
  rh.ray.org_y = static_cast<float>(origin.y);
  rh.ray.org_z = static_cast<float>(origin.z);
  rh.ray.dir_x = static_cast<float>(direction.x);
  rh.ray.dir_y = static_cast<float>(direction.y);
  rh.ray.dir_z = static_cast<float>(direction.z);
  rh.ray.tnear = static_cast<float>(tMin);
  rh.ray.tfar = std::isfinite(tMax) ? static_cast<float>(tMax) : INFINITY;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(asScene(scene_), &context, &rh);
  checkDevice(asDevice(device_), "Embree ray query failed");
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  const double u = rh.hit.u, v = rh.hit.v;
  if (!quads_) {
    hit.triangle = rh.hit.primID;
    hit.barycentric = {1.0 - u - v, u, v};
  } else if (u + v <= 1.0) {  // Embree's (e0, e1, e3) = (q1, q2, q0): q1 + u (q2 - q1) + v (q0 - q1)
    hit.triangle = 2 * rh.hit.primID;
    hit.barycentric = {v, 1.0 - u - v, u};
  } else {  // (e2, e3, e1) = (q3, q0, q2): q3 + (1 - u) (q0 - q3) + (1 - v) (q2 - q3)
    hit.triangle = 2 * rh.hit.primID + 1;
    hit.barycentric = {1.0 - u, 1.0 - v, u + v - 1.0};
  }
  const auto& tri = mesh_.triangles[hit.triangle];
  const glm::dvec3 a = mesh_.positions[tri[0]], b = mesh_.positions[tri[1]], c = mesh_.positions[tri[2]];
  hit.point = hit.barycentric.x * a + hit.barycentric.y * b + hit.barycentric.z * c;
  hit.t = double(rh.ray.tfar);
  const glm::dvec3 n = glm::cross(b - a, c - a);
  hit.geometricNormal = glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0.0);
  return hit;
}

}  // namespace cubist
