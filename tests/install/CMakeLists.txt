# The install tree, the Debian packages, and a game's asset build against the installed
# package (docs/asset-build.md). They reuse this build: installing copies what is built and
# builds nothing.
set(CUBIST_STAGE ${PROJECT_BINARY_DIR}/test-output/stage)
find_program(CUBIST_GLSLANG glslangValidator)

add_test(NAME install_tree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_tree_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CUBIST_STAGE} "${CUBIST_GLSLANG}" ${CUBIST_BUILD_RUNTIME})
set_tests_properties(install_tree PROPERTIES FIXTURES_SETUP CubistStage)

add_test(NAME asset_build_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/asset_build_example_test.sh
          ${CUBIST_STAGE} ${PROJECT_SOURCE_DIR}/examples/asset-build ${PROJECT_SOURCE_DIR}/content
          ${PROJECT_BINARY_DIR}/test-output/asset-build ${CMAKE_MAKE_PROGRAM})
set_tests_properties(asset_build_example PROPERTIES FIXTURES_REQUIRED CubistStage TIMEOUT 300)

# Installs into /usr and removes again: skipped (77) unless root with dpkg.
add_test(NAME debian_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/debian_package_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/examples/asset-build
          ${PROJECT_BINARY_DIR}/test-output/debian-package ${CMAKE_MAKE_PROGRAM})
set_tests_properties(debian_package PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
