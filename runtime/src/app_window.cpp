// The tools' window (cubist/runtime/app_window.h): the viewer's Vulkan pieces (instance,
// device, swapchain, the scene renderer's base pass) with Dear ImGui taking its input from
// the caller, not from GLFW's callbacks, so a replayed frame and a live one are the same.
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "cubist/runtime/app_window.h"

#include <algorithm>
#include <array>
#include <map>

#include <glm/geometric.hpp>
#include <imgui.h>
#include <backends/imgui_impl_vulkan.h>

#include "camera.h"
#include "context.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"
#include "pipeline.h"
#include "scene_renderer.h"
#include "swapchain.h"
#include "swapchain_capture.h"

namespace cubist::runtime {

glm::mat4 paneViewProjection(const PaneCamera& camera, float aspect, float sceneRadius) {
  return viewProjection({camera.target, camera.azimuthDegrees, camera.elevationDegrees, camera.distance}, aspect,
                        sceneRadius);
}

float paneFramingDistance(float radius, float aspect) { return framingDistance(radius, aspect); }

glm::vec3 paneEye(const PaneCamera& camera) {
  return eyePosition({camera.target, camera.azimuthDegrees, camera.elevationDegrees, camera.distance});
}

namespace {

std::string lastGlfwError() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description ? description : "unknown GLFW error";
}

const std::map<int, std::string>& keyNames() {
  static const std::map<int, std::string> names = [] {
    std::map<int, std::string> n;
    for (int k = GLFW_KEY_A; k <= GLFW_KEY_Z; ++k) n[k] = std::string(1, char('A' + (k - GLFW_KEY_A)));
    for (int k = GLFW_KEY_0; k <= GLFW_KEY_9; ++k) n[k] = std::string(1, char('0' + (k - GLFW_KEY_0)));
    for (int k = GLFW_KEY_F1; k <= GLFW_KEY_F12; ++k) {
      std::string name = std::to_string(k - GLFW_KEY_F1 + 1);
      name.insert(name.begin(), 'F');  // not "F" + ...: GCC 12 warns of a memcpy overlap there
      n[k] = name;
    }
    n[GLFW_KEY_ESCAPE] = "Escape";
    n[GLFW_KEY_DELETE] = "Delete";
    n[GLFW_KEY_BACKSPACE] = "Backspace";
    n[GLFW_KEY_ENTER] = "Enter";
    n[GLFW_KEY_TAB] = "Tab";
    n[GLFW_KEY_SPACE] = "Space";
    n[GLFW_KEY_LEFT] = "Left";
    n[GLFW_KEY_RIGHT] = "Right";
    n[GLFW_KEY_UP] = "Up";
    n[GLFW_KEY_DOWN] = "Down";
    return n;
  }();
  return names;
}

void checkBackendResult(VkResult result) {
  if (result != VK_SUCCESS) throw vk::VulkanError("Dear ImGui's Vulkan backend", result);
}

vk::UniqueDescriptorPool createFontPool(VkDevice device) {
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
  VkDescriptorPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  info.maxSets = 1;
  info.poolSizeCount = 1;
  info.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  CUBIST_VK(vkCreateDescriptorPool, device, &info, nullptr, &pool);
  return vk::UniqueDescriptorPool(device, pool);
}

// Unshared vertices with the triangle's own normal (flat shading), and every edge once.
DrawMesh drawMeshOf(const PaneSurface& surface) {
  DrawMesh mesh;
  mesh.center = surface.center;
  mesh.radius = surface.radius;
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(3 * surface.triangles.size());
  mesh.triangles.reserve(3 * surface.triangles.size());
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    const std::array<uint32_t, 3>& tri = surface.triangles[t];
    const glm::vec3 a = surface.positions[tri[0]], b = surface.positions[tri[1]], c = surface.positions[tri[2]];
    glm::vec3 n = glm::cross(b - a, c - a);
    n = glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0.0f, 1.0f, 0.0f);
    const uint32_t patch = surface.trianglePatch.empty() ? kGreyPatch : surface.trianglePatch[t];
    for (int k = 0; k < 3; ++k) {
      mesh.triangles.push_back({surface.positions[tri[k]], n, patch, 0u});
      edges.push_back(std::minmax(tri[k], tri[(k + 1) % 3]));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  mesh.edges.reserve(2 * edges.size());
  for (const auto& [u, v] : edges) {
    mesh.edges.push_back(surface.positions[u]);
    mesh.edges.push_back(surface.positions[v]);
  }
  return mesh;
}

}  // namespace

struct PreparedSurface::Mesh {
  DrawMesh draw;
};

PreparedSurface::PreparedSurface(const PaneSurface& surface) : mesh_(std::make_unique<Mesh>(Mesh{drawMeshOf(surface)})) {
  CUBIST_ASSERT(!surface.triangles.empty(), "a pane surface needs triangles");
}
PreparedSurface::~PreparedSurface() = default;
PreparedSurface::PreparedSurface(PreparedSurface&&) noexcept = default;
PreparedSurface& PreparedSurface::operator=(PreparedSurface&&) noexcept = default;

namespace {

constexpr uint32_t kFramesInFlight = 2;

struct FrameSlot {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  vk::UniqueSemaphore imageReady;
  vk::UniqueFence done;
};

}  // namespace

struct AppWindow::State {
  struct Glfw {
    Glfw() {
      if (!glfwInit()) throw InputError("cannot open a window (" + lastGlfwError() + "); a display is needed (Xvfb)");
    }
    ~Glfw() { glfwTerminate(); }
  } glfw;
  struct WindowDeleter {
    void operator()(GLFWwindow* w) const { glfwDestroyWindow(w); }
  };
  std::unique_ptr<GLFWwindow, WindowDeleter> window;
  std::optional<vk::Instance> instance;
  vk::UniqueSurface surface;
  std::optional<vk::Device> device;
  VkSurfaceFormatKHR format{};
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  vk::UniqueRenderPass pass;
  std::unique_ptr<vk::Swapchain> swapchain;
  bool screenshots = false;
  bool resized = false;
  vk::UniqueDescriptorPool fontPool;
  bool imguiContext = false, imguiRenderer = false;
  std::array<FrameSlot, kFramesInFlight> frames;
  uint32_t frameIndex = 0;
  std::vector<std::unique_ptr<vk::SceneRenderer>> renderers;
  Asset noAsset;  // the renderers draw base meshes only; they never read it
  // Gathered by the callbacks between two pollInput calls.
  std::vector<std::string> keys;
  double wheel = 0.0;

  ~State() {
    if (device) vkDeviceWaitIdle(device->get());
    renderers.clear();
    if (imguiRenderer) ImGui_ImplVulkan_Shutdown();
    if (imguiContext) ImGui::DestroyContext();
  }

  void rebuildSwapchain() {
    CUBIST_VK(vkDeviceWaitIdle, device->get());
    int w = 0, h = 0;
    glfwGetFramebufferSize(window.get(), &w, &h);
    VkSwapchainKHR old = swapchain ? swapchain->get() : VK_NULL_HANDLE;
    swapchain = std::make_unique<vk::Swapchain>(*device, surface.get(), format, depthFormat, pass.get(),
                                                VkExtent2D{uint32_t(w), uint32_t(h)}, old, screenshots);
    resized = false;
  }

  void initImGui() {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    imguiContext = true;
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // a window layout from another session would change what replays draw
    io.LogFilename = nullptr;
    ImGui::StyleColorsDark();
    for (const auto& [code, name] : keyNames()) {
      if (name == "Tab") io.KeyMap[ImGuiKey_Tab] = code;
      if (name == "Left") io.KeyMap[ImGuiKey_LeftArrow] = code;
      if (name == "Right") io.KeyMap[ImGuiKey_RightArrow] = code;
      if (name == "Up") io.KeyMap[ImGuiKey_UpArrow] = code;
      if (name == "Down") io.KeyMap[ImGuiKey_DownArrow] = code;
      if (name == "Delete") io.KeyMap[ImGuiKey_Delete] = code;
      if (name == "Backspace") io.KeyMap[ImGuiKey_Backspace] = code;
      if (name == "Enter") io.KeyMap[ImGuiKey_Enter] = code;
      if (name == "Escape") io.KeyMap[ImGuiKey_Escape] = code;
    }
    fontPool = createFontPool(device->get());
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = instance->get();
    info.PhysicalDevice = device->physical();
    info.Device = device->get();
    info.QueueFamily = device->queueFamily();
    info.Queue = device->queue();
    info.DescriptorPool = fontPool.get();
    info.Subpass = 0;
    info.MinImageCount = kFramesInFlight;
    info.ImageCount = kFramesInFlight;
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkBackendResult;
    if (!ImGui_ImplVulkan_Init(&info, pass.get())) throw vk::VulkanError("ImGui_ImplVulkan_Init", VK_ERROR_UNKNOWN);
    imguiRenderer = true;
    device->submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  }
};

AppWindow::AppWindow(const AppWindowOptions& options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  if (!glfwVulkanSupported()) throw InputError("no Vulkan loader or driver usable for windows was found");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  s.window.reset(glfwCreateWindow(int(options.width), int(options.height), options.title.c_str(), nullptr, nullptr));
  if (!s.window) throw InputError("cannot create a window (" + lastGlfwError() + ")");
  glfwSetWindowUserPointer(s.window.get(), &s);
  glfwSetKeyCallback(s.window.get(), [](GLFWwindow* w, int key, int, int action, int) {
    State& state = *static_cast<State*>(glfwGetWindowUserPointer(w));
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    const auto found = keyNames().find(key);
    if (found != keyNames().end()) state.keys.push_back(found->second);
  });
  glfwSetScrollCallback(s.window.get(), [](GLFWwindow* w, double, double dy) { static_cast<State*>(glfwGetWindowUserPointer(w))->wheel += dy; });
  glfwSetFramebufferSizeCallback(s.window.get(), [](GLFWwindow* w, int, int) { static_cast<State*>(glfwGetWindowUserPointer(w))->resized = true; });

  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (!names) throw InputError("this window system cannot show Vulkan output (" + lastGlfwError() + ")");
  s.instance.emplace(std::vector<const char*>(names, names + count), options.gpu.validation, options.gpu.log);
  VkSurfaceKHR surfaceHandle = VK_NULL_HANDLE;
  vk::check(glfwCreateWindowSurface(s.instance->get(), s.window.get(), nullptr, &surfaceHandle),
            "glfwCreateWindowSurface");
  s.surface = vk::UniqueSurface(s.instance->get(), surfaceHandle);
  const std::vector<vk::PhysicalDeviceInfo> devices = vk::listPhysicalDevices(s.instance->get(), s.surface.get());
  s.device.emplace(vk::choosePhysicalDevice(devices, options.gpu.device),
                   std::vector<const char*>{VK_KHR_SWAPCHAIN_EXTENSION_NAME});
  s.format = vk::chooseSurfaceFormat(s.device->physical(), s.surface.get());
  s.screenshots = options.screenshots;
  if (s.screenshots && !vk::SwapchainCapture::supports(s.format.format))
    throw InputError("the window's swapchain format is not one a screenshot can be taken of (8-bit RGBA or BGRA)");
  s.depthFormat = vk::chooseDepthFormat(s.device->physical());
  s.pass = vk::createRenderPass(s.device->get(), s.format.format, s.depthFormat, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
  s.rebuildSwapchain();
  for (FrameSlot& frame : s.frames) {
    VkCommandBufferAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    alloc.commandPool = s.device->commandPool();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    CUBIST_VK(vkAllocateCommandBuffers, s.device->get(), &alloc, &frame.cmd);
    frame.imageReady = vk::createSemaphore(s.device->get());
    frame.done = vk::createFence(s.device->get(), true);
  }
  s.initImGui();
}

AppWindow::~AppWindow() = default;

void AppWindow::setSurface(std::size_t index, const PaneSurface& surface) {
  setSurface(index, PreparedSurface(surface));
}

void AppWindow::setSurface(std::size_t index, const PreparedSurface& surface) {
  State& s = *state_;
  CUBIST_VK(vkDeviceWaitIdle, s.device->get());
  const DrawMesh& mesh = surface.mesh().draw;
  if (s.renderers.size() <= index) s.renderers.resize(index + 1);
  if (s.renderers[index])
    s.renderers[index]->replaceBaseMesh(mesh);
  else
    s.renderers[index] = std::make_unique<vk::SceneRenderer>(*s.device, s.noAsset, mesh, nullptr, s.pass.get(),
                                                             TessSpacing::Equal);
}

void AppWindow::setSurfaceColors(std::size_t index, const std::vector<uint32_t>& trianglePatch) {
  State& s = *state_;
  if (index >= s.renderers.size() || !s.renderers[index])
    throw InputError("surface " + std::to_string(index) + " is recoloured before it is set");
  CUBIST_VK(vkDeviceWaitIdle, s.device->get());
  s.renderers[index]->recolorBaseMesh(trianglePatch);
}

AppInput AppWindow::pollInput() {
  State& s = *state_;
  glfwPollEvents();
  AppInput input;
  glfwGetCursorPos(s.window.get(), &input.mouseX, &input.mouseY);
  input.buttons = {glfwGetMouseButton(s.window.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS,
                   glfwGetMouseButton(s.window.get(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS,
                   glfwGetMouseButton(s.window.get(), GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS};
  input.wheel = s.wheel;
  input.keysPressed = std::move(s.keys);
  s.keys.clear();
  s.wheel = 0.0;
  const auto held = [&](int a, int b) {
    return glfwGetKey(s.window.get(), a) == GLFW_PRESS || glfwGetKey(s.window.get(), b) == GLFW_PRESS;
  };
  input.ctrl = held(GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL);
  input.shift = held(GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT);
  return input;
}

bool AppWindow::shouldClose() const { return glfwWindowShouldClose(state_->window.get()); }
void AppWindow::requestClose() { glfwSetWindowShouldClose(state_->window.get(), GLFW_TRUE); }
int AppWindow::width() const { return int(state_->swapchain->extent().width); }
int AppWindow::height() const { return int(state_->swapchain->extent().height); }

bool AppWindow::beginFrame(const AppInput& input, double deltaSeconds) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(width()), float(height()));
  io.DeltaTime = float(std::max(deltaSeconds, 1e-4));
  io.MousePos = ImVec2(float(input.mouseX), float(input.mouseY));
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = input.buttons[std::size_t(b)];
  io.MouseWheel = float(input.wheel);
  std::fill(std::begin(io.KeysDown), std::end(io.KeysDown), false);
  for (const std::string& key : input.keysPressed)
    for (const auto& [code, name] : keyNames())
      if (name == key && code < int(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[code] = true;
  io.KeyCtrl = input.ctrl;
  io.KeyShift = input.shift;
  ImGui_ImplVulkan_NewFrame();
  ImGui::NewFrame();
  return io.WantCaptureMouse;
}

void AppWindow::endFrame(const std::vector<Pane>& panes, const std::optional<std::filesystem::path>& screenshot) {
  State& s = *state_;
  ImGui::Render();
  if (s.resized) s.rebuildSwapchain();
  FrameSlot& frame = s.frames[s.frameIndex];
  s.frameIndex = (s.frameIndex + 1) % kFramesInFlight;
  VkFence fence = frame.done.get();
  CUBIST_VK(vkWaitForFences, s.device->get(), 1, &fence, VK_TRUE, UINT64_MAX);
  uint32_t image = 0;
  const VkResult acquired = vkAcquireNextImageKHR(s.device->get(), s.swapchain->get(), UINT64_MAX,
                                                  frame.imageReady.get(), VK_NULL_HANDLE, &image);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    s.resized = true;
    return;  // the interface laid out this frame is dropped; the next one draws
  }
  if (acquired != VK_SUBOPTIMAL_KHR) vk::check(acquired, "vkAcquireNextImageKHR");
  CUBIST_VK(vkResetFences, s.device->get(), 1, &fence);

  std::optional<vk::SwapchainCapture> capture;
  if (screenshot) capture.emplace(*s.device, s.swapchain->extent(), s.format.format);
  vk::beginOneTimeCommands(frame.cmd);
  vk::beginSwapchainPass(frame.cmd, s.pass.get(), *s.swapchain, image, vk::kBackground);
  for (const Pane& pane : panes) {
    if (pane.surface >= s.renderers.size() || !s.renderers[pane.surface] || pane.width <= 0 || pane.height <= 0)
      continue;
    vk::FrameView view;
    view.extent = {uint32_t(pane.width), uint32_t(pane.height)};
    view.origin = {pane.x, pane.y};
    view.azimuthDegrees = pane.camera.azimuthDegrees;
    view.elevationDegrees = pane.camera.elevationDegrees;
    view.distance = pane.camera.distance;
    view.wireframe = pane.wireframe;
    view.color = pane.patchColors ? ColorMode::Patches : ColorMode::Shaded;
    view.base = true;
    view.packedColors = pane.packedColors;
    s.renderers[pane.surface]->record(frame.cmd, view);
  }
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), frame.cmd);
  vkCmdEndRenderPass(frame.cmd);
  if (capture) capture->record(frame.cmd, s.swapchain->image(image));
  CUBIST_VK(vkEndCommandBuffer, frame.cmd);

  if (vk::submitAndPresent(*s.device, frame.cmd, frame.imageReady.get(), fence, *s.swapchain, image))
    s.resized = true;
  if (capture) {
    CUBIST_VK(vkWaitForFences, s.device->get(), 1, &fence, VK_TRUE, UINT64_MAX);
    writePng(*screenshot, capture->pixels());
  }
}

}  // namespace cubist::runtime
