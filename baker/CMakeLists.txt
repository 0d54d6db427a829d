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
