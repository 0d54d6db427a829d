// The interactive viewer: a GLFW window, a FIFO swapchain, and an orbit camera.
//   left drag: orbit   wheel: zoom   W: wireframe   +/-: tessellation finer/coarser
//   C: next colouring   B: base mesh / ACC surface   D: displacement on/off   Esc: quit
//   1-4: pick a morph target   [ / ]: its weight down / up by 0.1
//   K: culling on/off   S: statistics overlay on/off
// The title shows the mode, the tessellation, the morph weights and the frame time; the
// overlay (stats_overlay.h) what the last finished frame drew.
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include "camera.h"
#include "patch_mesh.h"
#include "cubist/engine/error.h"
#include "cubist/runtime/view.h"
#include "pipeline_statistics.h"
#include "scene_renderer.h"
#include "stats_overlay.h"
#include "swapchain.h"
#include "swapchain_capture.h"
#include "window_controls.h"

namespace cubist::runtime {
namespace {

std::string lastGlfwError() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description ? description : "unknown GLFW error";
}

struct GlfwSession {
  GlfwSession() {
    if (!glfwInit())
      throw InputError("cannot open a window (" + lastGlfwError() + "); use --headless -o out.png without a display");
  }
  ~GlfwSession() { glfwTerminate(); }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
};

struct WindowDeleter {
  void operator()(GLFWwindow* window) const { glfwDestroyWindow(window); }
};

std::optional<ControlKey> controlKeyOf(int key) {
  switch (key) {
    case GLFW_KEY_W: return ControlKey::Wireframe;
    case GLFW_KEY_C: return ControlKey::NextColor;
    case GLFW_KEY_H: return ControlKey::NextHeatMap;
    case GLFW_KEY_B: return ControlKey::BaseMesh;
    case GLFW_KEY_D: return ControlKey::Displacement;
    case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: return ControlKey::Finer;
    case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: return ControlKey::Coarser;
    case GLFW_KEY_1: return ControlKey::MorphTarget1;
    case GLFW_KEY_2: return ControlKey::MorphTarget2;
    case GLFW_KEY_3: return ControlKey::MorphTarget3;
    case GLFW_KEY_4: return ControlKey::MorphTarget4;
    case GLFW_KEY_LEFT_BRACKET: return ControlKey::MorphLess;
    case GLFW_KEY_RIGHT_BRACKET: return ControlKey::MorphMore;
    case GLFW_KEY_K: return ControlKey::Culling;
    case GLFW_KEY_S: return ControlKey::Statistics;
    default: return std::nullopt;
  }
}

Controls& controlsOf(GLFWwindow* window) { return *static_cast<Controls*>(glfwGetWindowUserPointer(window)); }

void installCallbacks(GLFWwindow* window) {
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    Controls& c = controlsOf(w);
    c.dragging = action == GLFW_PRESS;
    glfwGetCursorPos(w, &c.lastX, &c.lastY);
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    Controls& c = controlsOf(w);
    if (!c.dragging) return;
    constexpr double kDegreesPerPixel = 0.3;
    c.azimuth -= static_cast<float>((x - c.lastX) * kDegreesPerPixel);
    c.elevation = std::clamp(c.elevation + static_cast<float>((y - c.lastY) * kDegreesPerPixel), -89.0f, 89.0f);
    c.lastX = x;
    c.lastY = y;
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) {
    Controls& c = controlsOf(w);
    c.distance = std::max(c.minDistance, c.distance * std::pow(0.9f, static_cast<float>(dy)));
  });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    if (const std::optional<ControlKey> control = controlKeyOf(key)) applyKey(controlsOf(w), *control);
  });
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) { controlsOf(w).resized = true; });
}

std::vector<const char*> requiredInstanceExtensions() {
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (!names) throw InputError("this window system cannot show Vulkan output (" + lastGlfwError() + ")");
  return {names, names + count};
}

VkExtent2D framebufferSize(GLFWwindow* window) {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window, &width, &height);
  return {static_cast<uint32_t>(width), static_cast<uint32_t>(height)};
}

// Frames recorded before the first of them must have finished: each has its own command
// buffer, semaphore, fence and statistics query.
constexpr uint32_t kFramesInFlight = 2;

// What a submitted frame drew, as recorded: kept until its fence lets the device's counts be
// read, so that the overlay shows one finished frame's numbers with the settings it had.
struct SubmittedFrame {
  vk::PatchDrawStats drawn;
  Controls controls;
};

struct FrameSync {
  VkCommandBuffer cmd = VK_NULL_HANDLE;  // freed with the device's pool
  vk::UniqueSemaphore imageReady;
  vk::UniqueFence done;
  std::optional<SubmittedFrame> submitted;  // until its statistics were read
};

FrameSync createFrameSync(const vk::Device& device) {
  VkCommandBufferAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  alloc.commandPool = device.commandPool();
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  FrameSync frame;
  CUBIST_VK(vkAllocateCommandBuffers, device.get(), &alloc, &frame.cmd);
  frame.imageReady = vk::createSemaphore(device.get());
  frame.done = vk::createFence(device.get(), true);
  return frame;
}

// What one frame's commands hold beside the scene.
struct FrameExtras {
  const vk::PipelineStatistics& counter;
  uint32_t query = 0;  // the frame's own query in `counter`
  vk::StatsOverlay* overlay = nullptr;  // null: overlay hidden
  const std::vector<std::string>* overlayLines = nullptr;
  const vk::SwapchainCapture* capture = nullptr;  // the last frame of a --screenshot run
};

vk::PatchDrawStats recordFrame(VkCommandBuffer cmd, VkRenderPass pass, const vk::Swapchain& swapchain,
                               uint32_t image, const vk::SceneRenderer& renderer, const vk::FrameView& view,
                               const FrameExtras& extras) {
  vk::beginOneTimeCommands(cmd);
  extras.counter.reset(cmd, extras.query);  // outside the render pass, as resets must be
  vk::beginSwapchainPass(cmd, pass, swapchain, image, vk::kBackground);
  // The query counts the scene alone: the overlay's own triangles come after it.
  extras.counter.begin(cmd, extras.query);
  const vk::PatchDrawStats drawn = renderer.record(cmd, view);
  extras.counter.end(cmd, extras.query);
  if (extras.overlay) extras.overlay->record(cmd, *extras.overlayLines);
  vkCmdEndRenderPass(cmd);
  if (extras.capture) extras.capture->record(cmd, swapchain.image(image));
  CUBIST_VK(vkEndCommandBuffer, cmd);
  return drawn;
}

// Submits the recorded frame and presents `image`; true when the swapchain no longer
// matches the window and must be rebuilt.
bool submitAndPresent(const vk::Device& device, const FrameSync& frame, const vk::Swapchain& swapchain,
                      uint32_t image) {
  return vk::submitAndPresent(device, frame.cmd, frame.imageReady.get(), frame.done.get(), swapchain, image);
}

std::unique_ptr<GLFWwindow, WindowDeleter> createWindow(const RenderOptions& options) {
  if (!glfwVulkanSupported()) throw InputError("no Vulkan loader or driver usable for windows was found");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  std::unique_ptr<GLFWwindow, WindowDeleter> window(glfwCreateWindow(
      static_cast<int>(options.width), static_cast<int>(options.height), "cubist-view", nullptr, nullptr));
  if (!window) throw InputError("cannot create a window (" + lastGlfwError() + ")");
  return window;
}

vk::UniqueSurface createSurface(const vk::Instance& instance, GLFWwindow* window) {
  VkSurfaceKHR surfaceHandle = VK_NULL_HANDLE;
  vk::check(glfwCreateWindowSurface(instance.get(), window, nullptr, &surfaceHandle), "glfwCreateWindowSurface");
  return vk::UniqueSurface(instance.get(), surfaceHandle);
}

// The window's starting controls: the options' view, framed on the mesh.
Controls initialControls(const RenderOptions& options, const DrawMesh& mesh, const vk::SceneRenderer& renderer,
                         const std::vector<MorphWeight>& morphTargets, const vk::MorphSelection& morph) {
  Controls controls;
  controls.azimuth = options.azimuthDegrees;
  controls.elevation = options.elevationDegrees;
  controls.distance = options.distance.value_or(
      framingDistance(mesh.radius, static_cast<float>(options.width) / static_cast<float>(options.height)));
  controls.minDistance = mesh.radius * 0.05f;
  controls.wireframe = options.wireframe;
  controls.color = options.color;
  controls.base = options.base;
  controls.canTessellate = renderer.hasPatches();
  controls.tess = options.tess;
  controls.canCull = renderer.patchMesh() && renderer.patchMesh()->hasBounds;
  controls.hasDisplacement = renderer.hasDisplacement();
  controls.displacement = options.displacement;
  controls.displacementScale = options.displacementScale;
  for (const MorphWeight& target : morphTargets) controls.morphNames.push_back(target.name);
  controls.morphWeights = morph.weights;
  return controls;
}

// What the window draws into: its surface's swapchain, rebuilt whole when the window changes.
struct Presentation {
  const vk::Device& device;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkSurfaceFormatKHR format{};
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  VkRenderPass pass = VK_NULL_HANDLE;
  GLFWwindow* window = nullptr;
  bool copyable = false;  // --screenshot: the images can be copied from
  std::unique_ptr<vk::Swapchain> swapchain;

  void create() {
    VkSwapchainKHR old = swapchain ? swapchain->get() : VK_NULL_HANDLE;
    swapchain = std::make_unique<vk::Swapchain>(device, surface, format, depthFormat, pass,
                                                framebufferSize(window), old, copyable);
  }
  void rebuild(Controls& controls) {
    CUBIST_VK(vkDeviceWaitIdle, device.get());
    create();
    controls.resized = false;
  }
};

// Polls input; false while the window is minimised (nothing to draw into), after waiting for
// the next event.
bool pollInput(GLFWwindow* window) {
  glfwPollEvents();
  VkExtent2D size = framebufferSize(window);
  if (size.width == 0 || size.height == 0) {
    glfwWaitEvents();
    return false;
  }
  return true;
}

// Waits for the frame's previous use and acquires a swapchain image for it; nullopt when the
// swapchain is out of date (the frame's fence is then left signalled).
std::optional<uint32_t> acquireImage(const vk::Device& device, const FrameSync& frame, const vk::Swapchain& swapchain) {
  VkFence fence = frame.done.get();
  CUBIST_VK(vkWaitForFences, device.get(), 1, &fence, VK_TRUE, UINT64_MAX);
  uint32_t image = 0;
  VkResult acquired = vkAcquireNextImageKHR(device.get(), swapchain.get(), UINT64_MAX, frame.imageReady.get(),
                                            VK_NULL_HANDLE, &image);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) return std::nullopt;
  if (acquired != VK_SUBOPTIMAL_KHR) vk::check(acquired, "vkAcquireNextImageKHR");
  CUBIST_VK(vkResetFences, device.get(), 1, &fence);  // only now: a skipped frame must not leave it unsignalled
  return image;
}

vk::FrameView frameView(const Controls& controls, VkExtent2D extent) {
  return {extent, controls.azimuth, controls.elevation, controls.distance,
          controls.wireframe, controls.color, controls.base, controls.tess,
          controls.displacement, controls.displacementScale, controls.morphWeights};
}

// Frame time: between consecutive frames (FIFO paces them), the mean of the last 30 (half a
// second at 60 Hz: steady enough to read, recent enough to follow a key press); the title
// twice a second.
class FrameTimer {
public:
  void tick(GLFWwindow* window, const Controls& controls) {
    Clock::time_point now = Clock::now();
    intervals_[next_] = std::chrono::duration<double>(now - last_).count();
    next_ = (next_ + 1) % intervals_.size();
    count_ = std::min(count_ + 1, intervals_.size());
    last_ = now;
    if (now - titled_ > std::chrono::milliseconds(500)) {
      glfwSetWindowTitle(window, windowTitle(controls, meanSeconds() * 1e3).c_str());
      titled_ = now;
    }
  }
  double meanSeconds() const {
    double sum = 0.0;
    for (std::size_t i = 0; i < count_; ++i) sum += intervals_[i];
    return count_ ? sum / static_cast<double>(count_) : 0.0;
  }

private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_ = Clock::now(), titled_ = last_;
  std::array<double, 30> intervals_{};
  std::size_t next_ = 0, count_ = 0;
};

// Everything one window frame uses, set up before the loop.
struct WindowLoop {
  GLFWwindow* window = nullptr;
  const vk::Device& device;
  VkRenderPass pass = VK_NULL_HANDLE;
  const vk::SceneRenderer& renderer;
  const RenderOptions& options;
  Controls& controls;
  Presentation& presentation;
  vk::StatsOverlay& overlay;
};

// The overlay's numbers: the last finished frame's, with the settings it was drawn with.
struct ShownStats {
  std::optional<FrameStats> stats;
  Controls controls;
};

// Draws and presents one frame until the window closes or `window.frameLimit` frames were
// presented; the last of them into `window.screenshot` where asked.
void runFrames(const WindowLoop& loop, const WindowOptions& window) {
  static_assert(kFramesInFlight == 2, "one createFrameSync per frame in flight below");
  std::array<FrameSync, kFramesInFlight> frames{createFrameSync(loop.device), createFrameSync(loop.device)};
  const vk::PipelineStatistics counter(loop.device, kFramesInFlight);
  std::optional<vk::SwapchainCapture> capture;
  uint64_t presented = 0;
  FrameTimer timer;
  ShownStats shown{std::nullopt, loop.controls};
  for (uint32_t frameIndex = 0; !glfwWindowShouldClose(loop.window); frameIndex = (frameIndex + 1) % kFramesInFlight) {
    if (!pollInput(loop.window)) continue;
    if (loop.controls.resized) loop.presentation.rebuild(loop.controls);

    FrameSync& frame = frames[frameIndex];
    const vk::Swapchain& swapchain = *loop.presentation.swapchain;
    std::optional<uint32_t> image = acquireImage(loop.device, frame, swapchain);
    // acquireImage waited for this slot's fence (whether or not it got an image), so the
    // frame it last carried has finished and its query holds that frame's counts.
    if (frame.submitted) {
      shown.stats = vk::frameStats(loop.renderer, frame.submitted->drawn, counter.results(frameIndex),
                                   frame.submitted->controls.base);
      shown.controls = std::move(frame.submitted->controls);
      frame.submitted.reset();
    }
    if (!image) {
      loop.presentation.rebuild(loop.controls);
      continue;
    }
    const bool last = window.frameLimit && presented + 1 >= *window.frameLimit;
    if (last && window.screenshot) capture.emplace(loop.device, swapchain.extent(), loop.presentation.format.format);
    std::vector<std::string> lines;
    if (loop.controls.statistics) {
      if (shown.stats) shown.stats->frameSeconds = timer.meanSeconds();
      lines = statisticsLines(shown.controls, shown.stats ? &*shown.stats : nullptr);
    }
    const FrameExtras extras{counter, frameIndex, loop.controls.statistics ? &loop.overlay : nullptr, &lines,
                             capture ? &*capture : nullptr};
    const vk::PatchDrawStats drawn = recordFrame(frame.cmd, loop.pass, swapchain, *image, loop.renderer,
                                                 frameView(loop.controls, swapchain.extent()), extras);
    timer.tick(loop.window, loop.controls);

    if (submitAndPresent(loop.device, frame, swapchain, *image)) loop.controls.resized = true;
    frame.submitted = SubmittedFrame{drawn, loop.controls};
    ++presented;
    if (last) break;
  }
  CUBIST_VK(vkDeviceWaitIdle, loop.device.get());
  if (window.screenshot) {
    if (!capture)
      throw InputError("the window closed before its last frame (--frames); no screenshot was taken");
    writePng(*window.screenshot, capture->pixels());
  }
}

}  // namespace

void runWindow(const Asset& asset, const RenderOptions& options, const GpuOptions& gpu,
               const WindowOptions& windowOptions) {
  if (windowOptions.screenshot && !windowOptions.frameLimit)
    throw InputError("a screenshot is taken of the last of a fixed number of frames: give --frames N");
  DrawMesh mesh = buildDrawMesh(asset);
  std::optional<PatchMesh> patches;
  if (!options.base) patches = buildPatchMesh(asset);
  GlfwSession glfw;
  std::unique_ptr<GLFWwindow, WindowDeleter> window = createWindow(options);

  vk::Instance instance(requiredInstanceExtensions(), gpu.validation, gpu.log);
  vk::UniqueSurface surface = createSurface(instance, window.get());
  std::vector<vk::PhysicalDeviceInfo> devices = vk::listPhysicalDevices(instance.get(), surface.get());
  vk::Device device(vk::choosePhysicalDevice(devices, gpu.device), {VK_KHR_SWAPCHAIN_EXTENSION_NAME});
  VkSurfaceFormatKHR format = vk::chooseSurfaceFormat(device.physical(), surface.get());
  if (windowOptions.screenshot && !vk::SwapchainCapture::supports(format.format))
    throw InputError("the window's swapchain format (" + std::to_string(format.format) +
                     ") is not one a screenshot can be taken of (8-bit RGBA or BGRA)");
  VkFormat depthFormat = vk::chooseDepthFormat(device.physical());
  vk::UniqueRenderPass pass =
      vk::createRenderPass(device.get(), format.format, depthFormat, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
  if (patches && !device.features().tessellationShader)
    throw InputError("the Vulkan device has no tessellation shaders; draw the flat base mesh with --base");
  const std::vector<MorphWeight> morphTargets = windowMorphTargets(asset, options.morph);
  const vk::MorphSelection morph = vk::selectMorphTargets(asset, morphTargets, "the asset");
  if (isHeatColor(options.color)) heatLegend(asset, options.color);  // says when the asset has none
  vk::SceneRenderer renderer(device, asset, mesh, patches ? &*patches : nullptr, pass.get(),
                             options.tess.spacing, morph.targets, true);

  Controls controls = initialControls(options, mesh, renderer, morphTargets, morph);
  controls.statistics = windowOptions.statistics;
  controls.hasPaint = asset.paint.has_value() && controls.canTessellate;
  if (options.color == ColorMode::Paint && !asset.paint)
    throw InputError("the asset has no paint; paint it with cubist-paint (or the editor) to colour it by paint");
  if (asset.heatMaps && controls.canTessellate) {
    controls.hasHeatMaps = true;
    for (ColorMode m : {ColorMode::Angle, ColorMode::Area, ColorMode::Distance})
      controls.legends.push_back(heatLegend(asset, m));
  }
  glfwSetWindowUserPointer(window.get(), &controls);
  installCallbacks(window.get());

  Presentation presentation{device, surface.get(), format, depthFormat, pass.get(), window.get(),
                            windowOptions.screenshot.has_value(), nullptr};
  presentation.create();
  // Built even while hidden, so that the S key shows it at once.
  vk::StatsOverlay overlay(instance, device, window.get(), pass.get(), kFramesInFlight);
  runFrames({window.get(), device, pass.get(), renderer, options, controls, presentation, overlay}, windowOptions);
}

}  // namespace cubist::runtime
