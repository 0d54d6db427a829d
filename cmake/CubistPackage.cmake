# What `cmake --install` adds beyond the targets' own install rules, and `cpack -G DEB`
# (docs/asset-build.md). Two install components, two Debian packages:
#   tools: cubist-bake and cubist-view          -> package cubist
#   dev:   Cubist::engine (library and headers), the GLSL sources, the CMake package
#                                               -> package cubist-dev
include(CMakePackageConfigHelpers)

set(CUBIST_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Cubist)

install(EXPORT CubistTargets NAMESPACE Cubist:: DESTINATION ${CUBIST_CMAKE_INSTALL_DIR} COMPONENT dev)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/package/CubistConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/package/CubistConfig.cmake
  INSTALL_DESTINATION ${CUBIST_CMAKE_INSTALL_DIR}
  PATH_VARS CUBIST_SHADER_INSTALL_DIR)
# Before 1.0 a minor version may change the API, so only the same major.minor matches.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/package/CubistConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/package/CubistConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/package/CubistConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/package/CubistBake.cmake
  DESTINATION ${CUBIST_CMAKE_INSTALL_DIR} COMPONENT dev)

# ---- cpack -G DEB ----
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cubist)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
# No CPACK_PACKAGE_DESCRIPTION_SUMMARY: CPack would put it above each package's own synopsis.
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_COMPONENTS_ALL tools dev)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "The Cubist project")
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)

set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME cubist)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION graphics)
set(CPACK_COMPONENT_TOOLS_DESCRIPTION
    "dense meshes to displaced Catmull-Clark subdivision assets (baker, viewer)\ncubist-bake turns a dense triangle mesh (with a polycube and sketched strokes, or none) into a .cubist asset: a coarse Catmull-Clark base mesh and per-face displacement tiles. cubist-view draws it with ACC patches in Vulkan tessellation shaders.")
# The executables' Depends come from dpkg-shlibdeps on the binaries as built, not from a list
# kept by hand. Drawing also needs a Vulkan driver, which no binary links.
set(CPACK_DEBIAN_TOOLS_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_TOOLS_PACKAGE_RECOMMENDS "mesa-vulkan-drivers | vulkan-icd")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME cubist-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "Cubist's asset reader library, GLSL sources and CMake package\nCubist::engine reads and checks .cubist assets and evaluates their ACC patches and displacement on the CPU; the GLSL stages draw them; find_package(Cubist) gives cubist_bake() for asset builds.")
# A static library and headers: what its users compile and link against, plus the baker
# that cubist_bake() runs.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "cubist (= ${PROJECT_VERSION}), libglm-dev, nlohmann-json3-dev (>= 3.10), libxxhash-dev")

include(CPack)
