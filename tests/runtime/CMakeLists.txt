# Runtime tests: cubist-view's CPU pieces, offscreen rendering, golden images, its command
# line and its windowed path. All of them run on lavapipe with validation enabled and fail
# on any validation message. Goldens live in tests/golden/; tools/update-goldens rewrites them.
add_library(cubist_runtime_test_support STATIC
  support/golden.cpp
  support/image_compare.cpp
  support/runtime_test_support.cpp)
target_include_directories(cubist_runtime_test_support PUBLIC support)
target_link_libraries(cubist_runtime_test_support
  PUBLIC cubist_engine
  PRIVATE cubist_openimageio GTest::gtest)
target_compile_definitions(cubist_runtime_test_support PRIVATE ${CUBIST_TEST_DEFINITIONS}
  CUBIST_VIEW_EXE="$<TARGET_FILE:cubist-view>")
cubist_target_warnings(cubist_runtime_test_support)
add_dependencies(cubist_runtime_test_support cubist-view)

find_program(CUBIST_XVFB_RUN xvfb-run)
target_compile_definitions(cubist_runtime_test_support PRIVATE CUBIST_XVFB_RUN="${CUBIST_XVFB_RUN}")

# Lavapipe renders on the CPU; give the rendering tests room on a loaded two-core machine.
set(render_props TIMEOUT 300)

cubist_add_gtest(runtime_unit_test
  SOURCES runtime_unit_test.cpp
  LIBS cubist_runtime cubist_runtime_test_support
  PROPERTIES ${render_props})
target_include_directories(runtime_unit_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

# cubist-view --bench-scene's untimed pieces: the reference reader, LOD choice, frame difference.
cubist_add_gtest(runtime_scene_bench_test
  SOURCES scene_bench_test.cpp
  LIBS cubist_runtime cubist_runtime_test_support)
target_include_directories(runtime_scene_bench_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

# The patch pipelines in-process: layout, batching, GPU-vs-CPU evaluation and watertightness.
cubist_add_gtest(runtime_patch_test
  SOURCES patch_test.cpp patch_checks.cpp
  LIBS cubist_runtime cubist_runtime_test_support
  PROPERTIES ${render_props})
target_include_directories(runtime_patch_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

cubist_add_gtest(runtime_patch_sample_test
  SOURCES patch_sample_test.cpp patch_checks.cpp
  LIBS cubist_runtime cubist_runtime_test_support
  PROPERTIES ${render_props} FIXTURES_REQUIRED CubistSampleAsset)
target_include_directories(runtime_patch_sample_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

# Culling: its geometry against brute force, and images with it on and off from many cameras.
cubist_add_gtest(runtime_culling_test
  SOURCES culling_test.cpp
  LIBS cubist_runtime cubist_runtime_test_support
  PROPERTIES ${render_props} FIXTURES_REQUIRED CubistSampleAsset)
target_include_directories(runtime_culling_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

cubist_add_gtest(runtime_cli_test
  SOURCES viewer_cli_test.cpp
  LIBS cubist_runtime_test_support nlohmann_json::nlohmann_json
  PROPERTIES ${render_props})

cubist_add_gtest(runtime_golden_generated_test
  SOURCES golden_generated_test.cpp
  LIBS cubist_runtime_test_support
  PROPERTIES ${render_props} LABELS golden)

cubist_add_gtest(runtime_golden_sample_test
  SOURCES golden_sample_test.cpp
  LIBS cubist_runtime_test_support nlohmann_json::nlohmann_json
  PROPERTIES ${render_props} LABELS golden FIXTURES_REQUIRED "CubistSampleAsset;CubistKitbashAsset;CubistPaintedAsset")

if(CUBIST_XVFB_RUN)
  cubist_add_gtest(runtime_window_test
    SOURCES viewer_window_test.cpp
    LIBS cubist_runtime_test_support
    PROPERTIES ${render_props})
else()
  message(WARNING "xvfb-run not found: the windowed cubist-view test is not built (install xvfb)")
endif()

# cubist-report's page of the sample bake: its numbers against report.json, and in headless
# Chromium (Debian's chromium, from tools/bootstrap) its images, console and a screenshot.
find_program(CUBIST_CHROMIUM NAMES chromium chromium-browser)
cubist_add_gtest(runtime_report_page_test
  SOURCES report_page_test.cpp
  LIBS cubist_runtime_test_support nlohmann_json::nlohmann_json
  PROPERTIES ${render_props} LABELS golden FIXTURES_REQUIRED CubistSampleAsset)
target_compile_definitions(runtime_report_page_test PRIVATE CUBIST_REPORT_EXE="$<TARGET_FILE:cubist-report>"
  $<$<BOOL:${CUBIST_CHROMIUM}>:CUBIST_CHROMIUM="${CUBIST_CHROMIUM}">)
add_dependencies(runtime_report_page_test cubist-report)
if(NOT CUBIST_CHROMIUM)
  message(WARNING "chromium not found: the report page is not checked in a browser (tools/bootstrap installs it)")
endif()

# The viewer's paint in-process: given after the renderer was built, as at its start.
cubist_add_gtest(runtime_paint_view_test
  SOURCES paint_view_test.cpp
  LIBS cubist_runtime cubist_runtime_test_support
  PROPERTIES ${render_props} FIXTURES_REQUIRED "CubistSampleAsset;CubistPaintedAsset")
target_include_directories(runtime_paint_view_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
