# The .cubist asset container: round trips, layout, and refusal of every kind of damage.
cubist_add_gtest(asset_test
  SOURCES asset_roundtrip_test.cpp asset_mutation_test.cpp chunk_file_test.cpp
          asset_displacement_test.cpp asset_morph_test.cpp asset_heat_test.cpp asset_paint_test.cpp data_uri_test.cpp
  LIBS cubist_engine)

# libFuzzer on decodeAsset. The reader's sources are compiled into the fuzzer itself (not
# linked from cubist_engine) so that libFuzzer's coverage instrumentation covers them.
if(CUBIST_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(engine_src ${PROJECT_SOURCE_DIR}/engine/src)
  add_executable(fuzz_asset_reader fuzz_asset_reader.cpp
    ${engine_src}/asset.cpp ${engine_src}/chunk_file.cpp ${engine_src}/error.cpp ${engine_src}/paint_sampling.cpp)
  target_include_directories(fuzz_asset_reader PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
  target_link_libraries(fuzz_asset_reader
    PRIVATE glm::glm nlohmann_json::nlohmann_json PkgConfig::XXHASH)
  target_compile_options(fuzz_asset_reader PRIVATE
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_asset_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  cubist_target_warnings(fuzz_asset_reader)
endif()
