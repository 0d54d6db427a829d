# runtime: the Vulkan viewer. Vulkan, GLFW, Dear ImGui and OpenImageIO stay inside runtime/src;
# the public header (cubist/runtime/view.h) names none of them.
# OpenImageIO through cubist_openimageio (cmake/CubistOpenImageIO.cmake; tests/runtime uses it too).

# Dear ImGui draws the window's statistics overlay (src/stats_overlay.cpp). Debian's
# libimgui-dev ships one static library (position-independent) with the core and its
# backends, imgui_impl_glfw and imgui_impl_vulkan among them, already compiled; its
# pkg-config file adds stb (the font rasteriser and rectangle packer the core calls).
# The archive is an imported STATIC library of its own, so that the link line puts GLFW and
# Vulkan, which its backends call, after it (the pkg-config target alone would list them
# before it, and the linker would drop them unused).
pkg_check_modules(IMGUI REQUIRED imgui)
find_library(CUBIST_IMGUI_ARCHIVE NAMES libimgui.a imgui HINTS ${IMGUI_LIBRARY_DIRS} REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# GLOBAL: the editor (editor/) lays out its interface with it too.
add_library(cubist_imgui STATIC IMPORTED GLOBAL)
set_target_properties(cubist_imgui PROPERTIES
  IMPORTED_LOCATION ${CUBIST_IMGUI_ARCHIVE}
  INTERFACE_INCLUDE_DIRECTORIES "${IMGUI_INCLUDE_DIRS}"
  INTERFACE_LINK_LIBRARIES "PkgConfig::STB;glfw;Vulkan::Vulkan")
# Another build of the package may leave the backends out: say so now, not at link time.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES cubist_imgui)
check_cxx_source_compiles([[
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
int main() { return ImGui_ImplGlfw_InitForVulkan(nullptr, false) && ImGui_ImplVulkan_Init(nullptr, VK_NULL_HANDLE); }
]] CUBIST_IMGUI_HAS_BACKENDS)
unset(CMAKE_REQUIRED_LIBRARIES)
if(NOT CUBIST_IMGUI_HAS_BACKENDS)
  message(FATAL_ERROR "${CUBIST_IMGUI_ARCHIVE} does not link with imgui_impl_glfw and imgui_impl_vulkan, which "
                      "cubist-view's statistics overlay needs (Debian 12's libimgui-dev has them compiled in)")
endif()

add_library(cubist_runtime STATIC
  src/app_window.cpp
  src/bench.cpp
  src/camera.cpp
  src/context.cpp
  src/displacement_textures.cpp
  src/draw_mesh.cpp
  src/frame_stats.cpp
  src/frame_timing.cpp
  src/heat_legend.cpp
  src/image_difference.cpp
  src/offscreen.cpp
  src/patch_mesh.cpp
  src/patch_renderer.cpp
  src/pipeline.cpp
  src/pipeline_statistics.cpp
  src/png.cpp
  src/reference_mesh.cpp
  src/report_page.cpp
  src/resources.cpp
  src/scene_bench.cpp
  src/scene_renderer.cpp
  src/stats_overlay.cpp
  src/swapchain.cpp
  src/uniform_surface.cpp
  src/vk_check.cpp
  src/window.cpp
  src/window_controls.cpp)
target_include_directories(cubist_runtime
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cubist_runtime
  PUBLIC cubist_engine
  PRIVATE cubist_imgui Vulkan::Vulkan glfw cubist_openimageio nlohmann_json::nlohmann_json)
# The shaders' C++/GLSL interface headers appear in runtime/src headers that tests include.
target_link_libraries(cubist_runtime PUBLIC cubist_shaders)
cubist_target_warnings(cubist_runtime)

# The page of a bake: report.json and the asset drawn by the headless renderer, as HTML.
add_executable(cubist-report src/report_main.cpp)
target_link_libraries(cubist-report PRIVATE cubist_runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
cubist_target_warnings(cubist-report)
set_target_properties(cubist-report PROPERTIES EXPORT_NAME report)
install(TARGETS cubist-report EXPORT CubistTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

add_executable(cubist-view src/main.cpp)
target_link_libraries(cubist-view PRIVATE cubist_runtime CLI11::CLI11)
cubist_target_warnings(cubist-view)
add_executable(Cubist::view ALIAS cubist-view)
set_target_properties(cubist-view PROPERTIES EXPORT_NAME view)
install(TARGETS cubist-view EXPORT CubistTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
