# engine: the shared core under both the baker and the runtime. It must never include
# anything from baker/ or runtime/, nor Vulkan or Embree (tests/layering checks it).
file(GLOB CUBIST_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cubist_engine STATIC ${CUBIST_ENGINE_SOURCES})
target_include_directories(cubist_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cubist_engine
  PUBLIC glm::glm
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::XXHASH)
cubist_target_warnings(cubist_engine)
