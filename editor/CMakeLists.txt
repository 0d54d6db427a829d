# editor: cubist-edit, above both the baker and the runtime (tools/check-layers): it sketches
# with the baker's own stroke snapping and segmentation, and draws through the runtime's
# AppWindow (cubist/runtime/app_window.h). The painting library (editor/paint, cubist_paint)
# is added from the top-level CMakeLists.txt, not from here; the Paint mode links it.
add_library(cubist_editor STATIC
  src/editor_app.cpp
  src/live_segmentation.cpp
  src/paint_mode.cpp
  src/replay.cpp
  src/sketch.cpp
  src/view_layout.cpp)
target_include_directories(cubist_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cubist_editor
  PUBLIC cubist_baker cubist_runtime cubist_paint
  PRIVATE cubist_imgui nlohmann_json::nlohmann_json Threads::Threads)
cubist_target_warnings(cubist_editor)

add_executable(cubist-edit app/main.cpp)
target_link_libraries(cubist-edit PRIVATE cubist_editor CLI11::CLI11)
cubist_target_warnings(cubist-edit)
set_target_properties(cubist-edit PROPERTIES EXPORT_NAME edit)
install(TARGETS cubist-edit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
