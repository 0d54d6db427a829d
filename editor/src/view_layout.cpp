#include "cubist/editor/view_layout.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

namespace cubist::editor {

std::array<PaneRect, 2> paneRects(int windowWidth, int windowHeight) {
  const int rest = std::max(2, windowWidth - kPanelWidth);
  const int half = rest / 2;
  return {PaneRect{kPanelWidth, 0, half, std::max(1, windowHeight)},
          PaneRect{kPanelWidth + half, 0, rest - half, std::max(1, windowHeight)}};
}

std::optional<ViewPreset> presetForKey(char key) {
  switch (key) {
    case '0': return ViewPreset::ThreeQuarter;
    case '1': return ViewPreset::Front;
    case '2': return ViewPreset::Back;
    case '3': return ViewPreset::Left;
    case '4': return ViewPreset::Right;
    case '5': return ViewPreset::Top;
    case '6': return ViewPreset::Bottom;
    case '7': return ViewPreset::BackRight;
    case '8': return ViewPreset::BackLeft;
    case '9': return ViewPreset::FrontLeft;
    default: return std::nullopt;
  }
}

Framing framingOf(const TriangleMesh& surface) {
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::dvec3& p : surface.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  Framing framing;
  framing.center = glm::vec3(0.5 * (lo + hi));
  double radius = 0.0;
  for (const glm::dvec3& p : surface.positions) radius = std::max(radius, glm::length(p - glm::dvec3(framing.center)));
  framing.radius = float(std::max(radius, 1e-6));
  return framing;
}

runtime::PaneCamera presetCamera(ViewPreset preset, const Framing& framing, float aspect) {
  runtime::PaneCamera camera;
  camera.target = framing.center;
  camera.distance = runtime::paneFramingDistance(framing.radius, aspect);
  // Azimuth 0 puts the eye on +Z looking down -Z (the front); elevation 89 rather than 90
  // keeps Y a usable up vector.
  switch (preset) {
    case ViewPreset::ThreeQuarter: camera.azimuthDegrees = 35.0f; camera.elevationDegrees = 25.0f; break;
    case ViewPreset::Front: break;
    case ViewPreset::Back: camera.azimuthDegrees = 180.0f; break;
    case ViewPreset::Left: camera.azimuthDegrees = -90.0f; break;
    case ViewPreset::Right: camera.azimuthDegrees = 90.0f; break;
    case ViewPreset::Top: camera.elevationDegrees = 89.0f; break;
    case ViewPreset::Bottom: camera.elevationDegrees = -89.0f; break;
    case ViewPreset::BackRight: camera.azimuthDegrees = 125.0f; camera.elevationDegrees = 25.0f; break;
    case ViewPreset::BackLeft: camera.azimuthDegrees = -145.0f; camera.elevationDegrees = 25.0f; break;
    case ViewPreset::FrontLeft: camera.azimuthDegrees = -55.0f; camera.elevationDegrees = 25.0f; break;
  }
  return camera;
}

std::optional<glm::dvec3> projectToWindow(const glm::dvec3& point, const runtime::PaneCamera& camera,
                                          const PaneRect& pane, const Framing& framing) {
  const glm::dmat4 vp(runtime::paneViewProjection(camera, pane.aspect(), framing.radius));
  const glm::dvec4 clip = vp * glm::dvec4(point, 1.0);
  if (clip.w <= 0.0) return std::nullopt;
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  // Vulkan's viewport: x and y from -1..1 to the pane's pixels (y already points down).
  return glm::dvec3(pane.x + (ndc.x + 1.0) * 0.5 * pane.width, pane.y + (ndc.y + 1.0) * 0.5 * pane.height, ndc.z);
}

WindowRay windowRay(double x, double y, const runtime::PaneCamera& camera, const PaneRect& pane,
                    const Framing& framing) {
  const glm::dmat4 inverse = glm::inverse(glm::dmat4(runtime::paneViewProjection(camera, pane.aspect(), framing.radius)));
  const double nx = 2.0 * (x - pane.x) / pane.width - 1.0, ny = 2.0 * (y - pane.y) / pane.height - 1.0;
  const auto unproject = [&](double z) {
    const glm::dvec4 p = inverse * glm::dvec4(nx, ny, z, 1.0);
    return glm::dvec3(p) / p.w;
  };
  const glm::dvec3 nearPoint = unproject(0.0), farPoint = unproject(1.0);
  return {nearPoint, farPoint - nearPoint};
}

std::optional<RayHit> pickSurface(const SurfaceQuery& surface, double x, double y, const runtime::PaneCamera& camera,
                                  const PaneRect& pane, const Framing& framing) {
  if (!pane.contains(x, y)) return std::nullopt;
  const WindowRay ray = windowRay(x, y, camera, pane, framing);
  return surface.intersect(ray.origin, ray.direction, 0.0, 1.0);
}

}  // namespace cubist::editor
