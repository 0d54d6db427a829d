# cubist-bake as a user runs it: bad inputs give a one-line error, exit 1 and no output.
cubist_add_gtest(bake_cli_test
  SOURCES bake_cli_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS cubist_engine nlohmann_json::nlohmann_json)
target_compile_definitions(bake_cli_test PRIVATE CUBIST_BAKE_EXE="$<TARGET_FILE:cubist-bake>")
add_dependencies(bake_cli_test cubist-bake)

# The content models baked as tools/bench bakes them (the armadillo: about 15 s).
cubist_add_gtest(content_bake_test
  SOURCES content_bake_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS cubist_engine nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 300)
target_compile_definitions(content_bake_test PRIVATE CUBIST_BAKE_EXE="$<TARGET_FILE:cubist-bake>")
add_dependencies(content_bake_test cubist-bake)

# The sample asset that the golden-image tests render: bunny-small on its hand-made polycube.
add_test(NAME bake_sample_asset
  COMMAND cubist-bake
    --mesh ${PROJECT_SOURCE_DIR}/content/meshes/bunny-small.off
    --polycube ${PROJECT_SOURCE_DIR}/content/bunny-small.polycube.json
    --strokes ${PROJECT_SOURCE_DIR}/content/bunny-small.strokes.json
    -o ${PROJECT_BINARY_DIR}/test-output/sample.cubist
    --report ${PROJECT_BINARY_DIR}/test-output/sample.report.json)
set_tests_properties(bake_sample_asset PROPERTIES FIXTURES_SETUP CubistSampleAsset)

# The morph sample asset (bunny-small plus the stretched copy that the test writes) that the
# runtime's morph tests and goldens draw: a second setup test of the same fixture.
add_test(NAME bake_morph_asset
  COMMAND bake_cli_test --gtest_filter=MorphBake.WritesTheMorphSampleAsset:MorphBake.WritesThePaintedMorphSampleAsset)
set_tests_properties(bake_morph_asset PROPERTIES FIXTURES_SETUP CubistSampleAsset)

# A test that runs cubist-bake on meshes it generates (tests/support/generated_meshes).
function(cubist_add_generated_bake_test name)
  cubist_add_gtest(${name}
    SOURCES ${name}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/../support/generated_meshes.cpp
    LIBS cubist_baker nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE CUBIST_BAKE_EXE="$<TARGET_FILE:cubist-bake>")
  add_dependencies(${name} cubist-bake)
endfunction()

# Meshes with handles: generated genus 1 and 2 meshes and the sample 3holes, baked by the
# command line; the Writes* cases and the 3holes bake make the assets the genus goldens draw.
cubist_add_generated_bake_test(genus_bake_test)
add_test(NAME bake_genus_assets COMMAND genus_bake_test --gtest_filter=GenusBake.Writes*)
set_tests_properties(bake_genus_assets PROPERTIES FIXTURES_SETUP CubistSampleAsset)
add_test(NAME bake_3holes_asset
  COMMAND cubist-bake
    --mesh ${PROJECT_SOURCE_DIR}/content/meshes/3holes.off
    --polycube ${PROJECT_SOURCE_DIR}/content/3holes.polycube.json
    --strokes ${PROJECT_SOURCE_DIR}/content/3holes.strokes.json
    -o ${PROJECT_BINARY_DIR}/test-output/3holes.cubist
    --report ${PROJECT_BINARY_DIR}/test-output/3holes.report.json)
set_tests_properties(bake_3holes_asset PROPERTIES FIXTURES_SETUP CubistSampleAsset)

# Zero-input bakes: an automatic polycube and control points, written beside the asset.
cubist_add_generated_bake_test(auto_bake_test)

# cubist-mesh-reference, the benchmark's meshoptimizer reference: skipped where it is not built.
cubist_add_gtest(mesh_reference_cli_test
  SOURCES mesh_reference_cli_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS nlohmann_json::nlohmann_json)
if(TARGET cubist-mesh-reference)
  target_compile_definitions(mesh_reference_cli_test PRIVATE
    CUBIST_MESH_REFERENCE_EXE="$<TARGET_FILE:cubist-mesh-reference>")
  add_dependencies(mesh_reference_cli_test cubist-mesh-reference)
endif()

# Hermetic bakes: bytes from contents, options and version only; the cache record; only the
# declared files read and written (under strace, where it is installed).
find_program(CUBIST_STRACE strace)
cubist_add_gtest(hermetic_bake_test
  SOURCES hermetic_bake_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS cubist_engine nlohmann_json::nlohmann_json PkgConfig::XXHASH)
target_compile_definitions(hermetic_bake_test PRIVATE
  CUBIST_BAKE_EXE="$<TARGET_FILE:cubist-bake>"
  CUBIST_PROJECT_VERSION="${PROJECT_VERSION}"
  STRACE_EXE="$<$<BOOL:${CUBIST_STRACE}>:${CUBIST_STRACE}>")
add_dependencies(hermetic_bake_test cubist-bake)

# report.json's worst places against a distance measured independently (the sample bake).
cubist_add_gtest(heat_report_test
  SOURCES heat_report_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS cubist_engine nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED CubistSampleAsset)
target_compile_definitions(heat_report_test PRIVATE CUBIST_BAKE_EXE="$<TARGET_FILE:cubist-bake>")
add_dependencies(heat_report_test cubist-bake)

# A hand-made polycube without strokes, fitted onto its mesh, against the zero-input bake.
cubist_add_gtest(user_polycube_bake_test
  SOURCES user_polycube_bake_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 300)
target_compile_definitions(user_polycube_bake_test PRIVATE CUBIST_BAKE_EXE="$<TARGET_FILE:cubist-bake>")
add_dependencies(user_polycube_bake_test cubist-bake)
