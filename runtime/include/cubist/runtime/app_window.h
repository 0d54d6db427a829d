#pragma once
// A window for the interactive tools above the runtime (cubist-edit): GLFW, Vulkan and Dear
// ImGui, none of whose types appear here. It draws triangle surfaces in panes, each with its
// own orbit camera, and the Dear ImGui interface the caller lays out between beginFrame() and
// endFrame(). Input is handed in each frame, read from the window or from a script (a
// replay), so that a scripted session draws what a person's would.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "cubist/runtime/view.h"

namespace cubist::runtime {

// The orbit camera the panes draw with (Y up; azimuth 0 looks down -Z), around `target`.
struct PaneCamera {
  glm::vec3 target{0.0f};
  float azimuthDegrees = 0.0f;
  float elevationDegrees = 0.0f;
  float distance = 1.0f;
};

// World to Vulkan clip space (y down, depth 0..1) exactly as a pane draws it, for picking and
// for drawing overlays at surface points. `sceneRadius` bounds the depth range.
glm::mat4 paneViewProjection(const PaneCamera& camera, float aspect, float sceneRadius);
// The distance at which a sphere of `radius` fills a pane of `aspect` = width / height.
float paneFramingDistance(float radius, float aspect);
glm::vec3 paneEye(const PaneCamera& camera);

// Triangles whose id is kGreyPatch are drawn grey; any other id has its own colour, the same
// in every pane (a patch of M and its counterpart on P share one).
inline constexpr uint32_t kGreyPatch = 0xffffffffu;

struct PaneSurface {
  std::vector<glm::vec3> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint32_t> trianglePatch;  // per triangle; empty: all grey
  glm::vec3 center{0.0f};               // a bounding sphere, for the depth range
  float radius = 1.0f;
};

// A surface turned into what the panes draw (flat-shaded vertices, its edges): the CPU half of
// AppWindow::setSurface, made on any thread (the editor makes it on its segmentation thread),
// so that the window's thread only uploads it.
class PreparedSurface {
public:
  explicit PreparedSurface(const PaneSurface& surface);
  ~PreparedSurface();
  PreparedSurface(PreparedSurface&&) noexcept;
  PreparedSurface& operator=(PreparedSurface&&) noexcept;
  struct Mesh;
  const Mesh& mesh() const { return *mesh_; }

private:
  std::unique_ptr<Mesh> mesh_;
};

// A rectangle of the window (pixels, origin top left) showing one surface.
struct Pane {
  std::size_t surface = 0;  // index given to setSurface
  int x = 0, y = 0, width = 1, height = 1;
  PaneCamera camera;
  bool patchColors = true;  // false: plain shaded
  bool wireframe = false;
  // The surface's triangle ids are colours: sRGB RGBA8 words, R in the low byte, alpha ignored
  // (the editor's painted surfaces); patchColors is then ignored.
  bool packedColors = false;
};

// One frame's input. Keys are named as the replay format names them (docs/editor-replay-format.md):
// "A".."Z", "0".."9", "Escape", "Delete", "Backspace", "Enter", "Tab", "Space", "Left", "Right",
// "Up", "Down", "F1".."F12".
struct AppInput {
  double mouseX = 0.0, mouseY = 0.0;
  std::array<bool, 3> buttons{false, false, false};  // left, right, middle: held
  double wheel = 0.0;                                // scroll steps this frame
  std::vector<std::string> keysPressed;              // pressed this frame
  bool ctrl = false, shift = false;                  // held
};

struct AppWindowOptions {
  std::string title = "cubist";
  uint32_t width = 1280, height = 720;
  GpuOptions gpu;
  // Frames can be read back (endFrame's screenshot); off by default, as the swapchain's
  // transfer usage can cost a GPU its colour compression.
  bool screenshots = false;
};

class AppWindow {
public:
  // Throws InputError when no window can be opened (no display) or no device can draw.
  explicit AppWindow(const AppWindowOptions& options);
  ~AppWindow();
  AppWindow(const AppWindow&) = delete;
  AppWindow& operator=(const AppWindow&) = delete;

  // Sets or replaces surface `index` (waits for the device to finish the frames in flight).
  void setSurface(std::size_t index, const PaneSurface& surface);
  void setSurface(std::size_t index, const PreparedSurface& surface);
  // New triangle ids (colours, for a Pane with packedColors) for surface `index`, one a triangle
  // of the surface it was set to: only its triangles are uploaded again (waits for the device).
  void setSurfaceColors(std::size_t index, const std::vector<uint32_t>& trianglePatch);

  // The window's events since the last call, as this frame's input.
  AppInput pollInput();
  bool shouldClose() const;
  void requestClose();
  int width() const;
  int height() const;

  // Starts the frame: Dear ImGui takes `input` (its windows and widgets may be laid out until
  // endFrame). True when the interface wants the mouse (the pointer is over one of its windows).
  bool beginFrame(const AppInput& input, double deltaSeconds);
  // Draws `panes`, then the interface, and presents. With `screenshot`, the presented frame is
  // also written there as PNG once it has finished.
  void endFrame(const std::vector<Pane>& panes, const std::optional<std::filesystem::path>& screenshot = {});

private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace cubist::runtime
