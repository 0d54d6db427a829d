# Kit-bashing (docs/design/kitbash.md): the recipe's checks in the library (no maps are made
# before a recipe is refused, so these are fast), and the content example baked by cubist-bake.
cubist_add_gtest(kitbash_recipe_test SOURCES kitbash_recipe_test.cpp LIBS cubist_baker)
cubist_add_gtest(kitbash_assembly_test SOURCES kitbash_assembly_test.cpp LIBS cubist_baker)

cubist_add_gtest(kitbash_bake_test
  SOURCES kitbash_bake_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS cubist_baker nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED CubistKitbashAsset)
target_compile_definitions(kitbash_bake_test PRIVATE CUBIST_BAKE_EXE="$<TARGET_FILE:cubist-bake>")
add_dependencies(kitbash_bake_test cubist-bake)

# The kit-bashed example, for its golden image (runtime_golden_sample_test); at levels 4, as the
# bake test checks it (about 70 s on two loaded cores; the demo bakes it at the default 5).
add_test(NAME bake_kitbash_asset
  COMMAND ${CMAKE_COMMAND} -E rm -f ${PROJECT_BINARY_DIR}/test-output/kitbash.obj
          ${PROJECT_BINARY_DIR}/test-output/kitbash.polycube.json ${PROJECT_BINARY_DIR}/test-output/kitbash.strokes.json)
add_test(NAME bake_kitbash_asset_bake
  COMMAND cubist-bake --kitbash ${PROJECT_SOURCE_DIR}/content/spot-bunny-ears.kitbash.json
    -o ${PROJECT_BINARY_DIR}/test-output/kitbash.cubist --report ${PROJECT_BINARY_DIR}/test-output/kitbash.report.json
    --levels 4)
set_tests_properties(bake_kitbash_asset PROPERTIES FIXTURES_SETUP CubistKitbashClean)
set_tests_properties(bake_kitbash_asset_bake PROPERTIES FIXTURES_REQUIRED CubistKitbashClean
  FIXTURES_SETUP CubistKitbashAsset TIMEOUT 300)
