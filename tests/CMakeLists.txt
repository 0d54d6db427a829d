find_package(GTest REQUIRED)
include(GoogleTest)

# Node.js runs the Khronos glTF-Validator (tests/support/validate_gltf.js; tools/bootstrap
# installs both): an empty path makes the tests that need it fail and say so.
find_program(CUBIST_NODE node)
if(NOT CUBIST_NODE)
  set(CUBIST_NODE "")
endif()

# Every test binary knows where the sources and the sample content are.
set(CUBIST_TEST_DEFINITIONS
  CUBIST_NODE="${CUBIST_NODE}"
  CUBIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CUBIST_CONTENT_DIR="${PROJECT_SOURCE_DIR}/content"
  CUBIST_BINARY_DIR="${PROJECT_BINARY_DIR}"
  CUBIST_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output")

# cubist_add_gtest(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2)
function(cubist_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${CUBIST_TEST_DEFINITIONS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  cubist_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${ARG_PROPERTIES})
endfunction()

file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/test-output)

# One folder per module; each owns its CMakeLists.txt.
foreach(module layering asset mesh_input inputs polycube_map kitbash base_fit cli paint runtime editor acc displacement install)
  if((module STREQUAL "runtime" OR module STREQUAL "editor") AND NOT CUBIST_BUILD_RUNTIME)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
