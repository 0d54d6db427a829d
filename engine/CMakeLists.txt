# engine: the shared core under both the baker and the runtime. It must never include
# anything from baker/ or runtime/, nor Vulkan or Embree (tests/layering checks it).
# It is also what Cubist installs for a game engine to read assets with (Cubist::engine).
file(GLOB CUBIST_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cubist_engine STATIC ${CUBIST_ENGINE_SOURCES})
add_library(Cubist::engine ALIAS cubist_engine)
set_target_properties(cubist_engine PROPERTIES EXPORT_NAME engine)

# <cubist/engine/version.h>: the project's version, generated beside the other headers.
set(CUBIST_ENGINE_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(version.h.in ${CUBIST_ENGINE_GENERATED}/cubist/engine/version.h @ONLY)

target_include_directories(cubist_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CUBIST_ENGINE_GENERATED}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# versioned_json.h, a public header, names nlohmann's types. xxHash stays inside the sources,
# but a static library passes it on to whoever links it: installed, as Cubist::xxhash, which
# CubistConfig.cmake makes (Debian has no CMake package for xxHash, and pkg-config's imported
# target would not survive the export).
target_link_libraries(cubist_engine
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:PkgConfig::XXHASH> $<INSTALL_INTERFACE:Cubist::xxhash>)
# A game may link the engine into a shared library of its own.
set_target_properties(cubist_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
cubist_target_warnings(cubist_engine)

install(TARGETS cubist_engine EXPORT CubistTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY include/cubist ${CUBIST_ENGINE_GENERATED}/cubist
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
