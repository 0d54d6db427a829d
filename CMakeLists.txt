cmake_minimum_required(VERSION 3.25)
project(Cubist VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CUBIST_BUILD_TESTS "Build the test suite" ON)
option(CUBIST_BUILD_RUNTIME "Build the Vulkan runtime (cubist-view)" ON)
option(CUBIST_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
# Where the GLSL sources are installed (shaders/CMakeLists.txt; CubistConfig.cmake names it).
set(CUBIST_SHADER_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/cubist/shaders)
include(cmake/CubistWarnings.cmake)

# Every dependency comes from Debian's packages through find_package; nothing is vendored.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMesh REQUIRED)
include(cmake/CubistOpenSubdiv.cmake)
include(cmake/CubistOpenImageIO.cmake)
find_package(embree 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# Optional: only cubist-mesh-reference (the benchmark's reference mesh) needs it.
find_package(meshoptimizer CONFIG QUIET)

add_subdirectory(engine)
add_subdirectory(baker)
# The painting library (engine only) and cubist-paint; the editor's Paint mode links it.
find_package(Threads REQUIRED)
add_subdirectory(editor/paint)
if(CUBIST_BUILD_RUNTIME)
  find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
  find_package(glfw3 3.3 REQUIRED)
  add_subdirectory(shaders)
  add_subdirectory(runtime)
  # cubist-edit sits above the baker, the runtime and the painting library (editor/CMakeLists.txt).
  add_subdirectory(editor)
endif()

# cmake --install, find_package(Cubist) and cubist_bake(), cpack -G DEB (docs/asset-build.md).
include(cmake/CubistPackage.cmake)

if(CUBIST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
