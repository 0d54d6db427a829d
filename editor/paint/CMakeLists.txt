# cubist_paint: painting over the parameterisation domain (docs/design/painting.md), on the
# engine alone: no Vulkan, no Embree, no baker (tools/check-layers). OpenImageIO writes the
# exported atlas. cubist-paint runs paint scripts and exports without the editor.
file(GLOB CUBIST_PAINT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cubist_paint STATIC ${CUBIST_PAINT_SOURCES})
target_include_directories(cubist_paint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cubist_paint
  PUBLIC cubist_engine
  PRIVATE nlohmann_json::nlohmann_json cubist_openimageio Threads::Threads)
cubist_target_warnings(cubist_paint)

add_executable(cubist-paint app/main.cpp)
target_link_libraries(cubist-paint PRIVATE cubist_paint CLI11::CLI11)
cubist_target_warnings(cubist-paint)
install(TARGETS cubist-paint RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
