# Displacement baking, tile packing, watertightness at every mip level, reconstruction and
# exports, on the bunny-small bake.
cubist_add_gtest(displacement_test
  SOURCES displacement_test.cpp
  LIBS cubist_baker cubist_openimageio)

# displacement_sampling.h is also GLSL: compile it (with patch_eval.h) in a tessellation
# evaluation shader, as the runtime uses it.
find_program(CUBIST_DISP_GLSLANG glslangValidator REQUIRED)
add_test(NAME displacement_sampling_glsl
  COMMAND ${CUBIST_DISP_GLSLANG} -V --target-env vulkan1.0
          -I${PROJECT_SOURCE_DIR}/engine/include
          ${CMAKE_CURRENT_SOURCE_DIR}/displacement_sampling_check.tese
          -o ${CMAKE_CURRENT_BINARY_DIR}/displacement_sampling_check.spv)
