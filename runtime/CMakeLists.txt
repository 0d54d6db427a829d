# runtime: the Vulkan viewer. Vulkan, GLFW and OpenImageIO stay inside runtime/src; the
# public header (cubist/runtime/view.h) names none of them.
# Debian 12's OpenImageIO package config lists /usr/include/opencv4, which nothing installs,
# so linking OpenImageIO::OpenImageIO fails at generate time. Link its libraries directly;
# its headers are under /usr/include anyway. (tests/runtime uses this target too.)
if(NOT TARGET cubist_openimageio)
  add_library(cubist_openimageio INTERFACE)
  target_link_libraries(cubist_openimageio INTERFACE
    $<TARGET_FILE:OpenImageIO::OpenImageIO> $<TARGET_FILE:OpenImageIO::OpenImageIO_Util>
    $<TARGET_NAME_IF_EXISTS:Imath::Imath>)
endif()

add_library(cubist_runtime STATIC
  src/camera.cpp
  src/context.cpp
  src/draw_mesh.cpp
  src/offscreen.cpp
  src/pipeline.cpp
  src/png.cpp
  src/resources.cpp
  src/scene_renderer.cpp
  src/swapchain.cpp
  src/vk_check.cpp
  src/window.cpp)
target_include_directories(cubist_runtime
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cubist_runtime
  PUBLIC cubist_engine
  PRIVATE cubist_shaders Vulkan::Vulkan glfw cubist_openimageio)
cubist_target_warnings(cubist_runtime)

add_executable(cubist-view src/main.cpp)
target_link_libraries(cubist-view PRIVATE cubist_runtime CLI11::CLI11)
cubist_target_warnings(cubist-view)
