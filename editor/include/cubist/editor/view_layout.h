#pragma once
// Where the editor draws M and P (two panes right of its panel), the cameras' presets, and the
// screen-to-surface ray that turns the pointer into a surface point. Replays and tests place
// the pointer with the same functions, so a scripted stroke lands where a person's would.
#include <array>
#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "cubist/baker/common/surface_query.h"
#include "cubist/runtime/app_window.h"

namespace cubist::editor {

// The interface panel's width on the left; the rest is split between M (left) and P (right).
inline constexpr int kPanelWidth = 300;

struct PaneRect {
  int x = 0, y = 0, width = 1, height = 1;
  bool contains(double px, double py) const { return px >= x && py >= y && px < x + width && py < y + height; }
  float aspect() const { return float(width) / float(height); }
};
// by sideIndex: 0 the mesh, 1 the polycube
std::array<PaneRect, 2> paneRects(int windowWidth, int windowHeight);

// Keys 1-6: front (looking down -Z), back, left, right, top, bottom; 0: the default three-quarter
// view from the front right, 7-9 the same from the back right, back left and front left.
enum class ViewPreset { ThreeQuarter, Front, Back, Left, Right, Top, Bottom, BackRight, BackLeft, FrontLeft };
std::optional<ViewPreset> presetForKey(char key);

// A sphere (centre, radius) bounding a surface: what its pane frames and bounds depth by.
struct Framing {
  glm::vec3 center{0.0f};
  float radius = 1.0f;
};
Framing framingOf(const TriangleMesh& surface);

runtime::PaneCamera presetCamera(ViewPreset preset, const Framing& framing, float aspect);

// Where `point` shows in the pane (window pixels), and its depth (0..1); nullopt behind the eye.
std::optional<glm::dvec3> projectToWindow(const glm::dvec3& point, const runtime::PaneCamera& camera,
                                          const PaneRect& pane, const Framing& framing);

// The ray under window pixel (x, y) of the pane, from the near plane (origin) to the far plane
// (origin + direction).
struct WindowRay {
  glm::dvec3 origin, direction;
};
WindowRay windowRay(double x, double y, const runtime::PaneCamera& camera, const PaneRect& pane,
                    const Framing& framing);

// The first surface point under window pixel (x, y) of the pane; nullopt where the ray misses.
std::optional<RayHit> pickSurface(const SurfaceQuery& surface, double x, double y, const runtime::PaneCamera& camera,
                                  const PaneRect& pane, const Framing& framing);

}  // namespace cubist::editor
