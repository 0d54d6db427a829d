# ACC patches (engine/acc_patches.h, patch_eval.h), measured against OpenSubdiv's limit.
cubist_add_gtest(acc_test
  SOURCES acc_reference.cpp acc_regular_test.cpp acc_irregular_test.cpp
          acc_watertight_test.cpp
  LIBS cubist_engine OpenSubdiv::osdCPU)

# patch_eval.h is also GLSL: compile it inside a tessellation evaluation shader so that a
# change that breaks the GLSL side fails ctest, with or without the runtime.
find_program(CUBIST_ACC_GLSLANG glslangValidator REQUIRED)
add_test(NAME acc_patch_eval_glsl
  COMMAND ${CUBIST_ACC_GLSLANG} -V --target-env vulkan1.0
          -I${PROJECT_SOURCE_DIR}/engine/include
          ${CMAKE_CURRENT_SOURCE_DIR}/patch_eval_check.tese
          -o ${CMAKE_CURRENT_BINARY_DIR}/patch_eval_check.spv)
