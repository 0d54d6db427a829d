# cubist_paint and cubist-paint: painting on the sample asset (the CubistSampleAsset fixture),
# the paint's export round trip through OpenImageIO's oiiotool, and the painted sample the
# paint golden draws (fixture CubistPaintedAsset).
cubist_add_gtest(paint_test
  SOURCES paint_test.cpp
  LIBS cubist_paint
  PROPERTIES FIXTURES_REQUIRED CubistSampleAsset)

find_program(CUBIST_OIIOTOOL oiiotool)
cubist_add_gtest(paint_cli_test
  SOURCES paint_cli_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/run_process.cpp
  LIBS cubist_paint cubist_openimageio nlohmann_json::nlohmann_json
  PROPERTIES FIXTURES_REQUIRED CubistSampleAsset)
target_compile_definitions(paint_cli_test PRIVATE CUBIST_PAINT_EXE="$<TARGET_FILE:cubist-paint>"
  CUBIST_OIIOTOOL="${CUBIST_OIIOTOOL}")
add_dependencies(paint_cli_test cubist-paint)

# The painted sample: a stroke over P across several base faces, then a stroke on M.
add_test(NAME paint_sample_asset
  COMMAND cubist-paint ${PROJECT_BINARY_DIR}/test-output/sample.cubist
    --polycube ${PROJECT_SOURCE_DIR}/content/bunny-small.polycube.json
    --script ${CMAKE_CURRENT_SOURCE_DIR}/sample-strokes.json
    -o ${PROJECT_BINARY_DIR}/test-output/sample-painted.cubist)
set_tests_properties(paint_sample_asset PROPERTIES FIXTURES_REQUIRED CubistSampleAsset FIXTURES_SETUP CubistPaintedAsset)
