# OpenSubdiv from Debian's libosd-dev. Its shipped CMake package config names static
# libraries that the package does not install (find_package fails at configure time), so the
# shared library and headers are found directly and wrapped as OpenSubdiv::osdCPU.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY NAMES osdCPU REQUIRED)
if(NOT TARGET OpenSubdiv::osdCPU)
  add_library(OpenSubdiv::osdCPU SHARED IMPORTED)
  set_target_properties(OpenSubdiv::osdCPU PROPERTIES
    IMPORTED_LOCATION "${OPENSUBDIV_CPU_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OPENSUBDIV_INCLUDE_DIR}")
endif()
message(STATUS "OpenSubdiv: ${OPENSUBDIV_CPU_LIBRARY}")
