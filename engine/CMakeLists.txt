# engine: the shared core under both the baker and the runtime. It must never include
# anything from baker/ or runtime/, nor Vulkan or Embree (tests/layering checks it).
file(GLOB CUBIST_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cubist_engine STATIC ${CUBIST_ENGINE_SOURCES})

# <cubist/engine/version.h>: the project's version, generated beside the other headers.
set(CUBIST_ENGINE_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(version.h.in ${CUBIST_ENGINE_GENERATED}/cubist/engine/version.h @ONLY)

target_include_directories(cubist_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CUBIST_ENGINE_GENERATED})
target_link_libraries(cubist_engine
  PUBLIC glm::glm
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::XXHASH)
cubist_target_warnings(cubist_engine)
