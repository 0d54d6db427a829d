# baker: the offline pipeline and cubist-bake. Depends on engine only; never on runtime/ or Vulkan.
file(GLOB_RECURSE CUBIST_BAKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cubist_baker STATIC ${CUBIST_BAKER_SOURCES})
target_include_directories(cubist_baker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cubist_baker
  PUBLIC cubist_engine Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE OpenMeshCore embree PkgConfig::XXHASH OpenMP::OpenMP_CXX cubist_openimageio
          OpenSubdiv::osdCPU)
cubist_target_warnings(cubist_baker)

# The pipeline that ties the stages together, and its command line.
add_executable(cubist-bake app/main.cpp)
target_link_libraries(cubist-bake PRIVATE cubist_baker CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::XXHASH)
cubist_target_warnings(cubist-bake)
# The installed package names it Cubist::bake; the alias gives this tree the same name.
add_executable(Cubist::bake ALIAS cubist-bake)
set_target_properties(cubist-bake PROPERTIES EXPORT_NAME bake)
install(TARGETS cubist-bake EXPORT CubistTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

# The reference a game would ship instead of an asset, for the benchmark: M simplified by
# meshoptimizer, measured as the bake measures. Built only where meshoptimizer is found.
if(TARGET meshoptimizer::meshoptimizer)
  add_executable(cubist-mesh-reference app/mesh_reference.cpp)
  target_link_libraries(cubist-mesh-reference
    PRIVATE cubist_baker meshoptimizer::meshoptimizer CLI11::CLI11 nlohmann_json::nlohmann_json)
  cubist_target_warnings(cubist-mesh-reference)
else()
  message(STATUS "meshoptimizer not found (Debian: libmeshoptimizer-dev): cubist-mesh-reference is not built")
endif()
