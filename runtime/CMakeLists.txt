# runtime: the Vulkan viewer. Vulkan, GLFW and OpenImageIO stay inside runtime/src; the
# public header (cubist/runtime/view.h) names none of them.
# OpenImageIO through cubist_openimageio (cmake/CubistOpenImageIO.cmake; tests/runtime uses it too).

add_library(cubist_runtime STATIC
  src/bench.cpp
  src/camera.cpp
  src/context.cpp
  src/displacement_textures.cpp
  src/draw_mesh.cpp
  src/frame_stats.cpp
  src/image_difference.cpp
  src/offscreen.cpp
  src/patch_mesh.cpp
  src/patch_renderer.cpp
  src/pipeline.cpp
  src/pipeline_statistics.cpp
  src/png.cpp
  src/reference_mesh.cpp
  src/resources.cpp
  src/scene_bench.cpp
  src/scene_renderer.cpp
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
  PRIVATE Vulkan::Vulkan glfw cubist_openimageio nlohmann_json::nlohmann_json)
# The shaders' C++/GLSL interface headers appear in runtime/src headers that tests include.
target_link_libraries(cubist_runtime PUBLIC cubist_shaders)
cubist_target_warnings(cubist_runtime)

add_executable(cubist-view src/main.cpp)
target_link_libraries(cubist-view PRIVATE cubist_runtime CLI11::CLI11)
cubist_target_warnings(cubist-view)
add_executable(Cubist::view ALIAS cubist-view)
set_target_properties(cubist-view PROPERTIES EXPORT_NAME view)
install(TARGETS cubist-view EXPORT CubistTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
