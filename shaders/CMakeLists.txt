# shaders: GLSL compiled to SPIR-V 1.0 at build time and embedded into the program, so
# cubist-view never looks for shader files at run time.
#
# Each stage is one file; its SPIR-V is reachable in C++ as cubist::shaders::<name>_<stage>()
# (base.vert -> base_vert()) from the generated header <cubist/shaders/embedded.h>.
# Headers under include/ are shared by GLSL and C++ (see draw_interface.h); the engine's
# include folder is on the GLSL include path too, so shaders that mirror engine code (ACC
# patch evaluation) can include the engine's C++/GLSL headers directly.
#
# A stage file can also be compiled into variants: `<name>=<file>:<DEFINE>,<DEFINE>` makes
# <name> from <file> with those preprocessor defines (patch_equal.tese is patch.tese with
# CUBIST_SPACING_EQUAL), reachable as <name>_<stage>() like any other.
set(CUBIST_SHADER_STAGES
  base.vert
  base.frag
  wire.vert
  wire.frag
  patch.vert
  patch.tesc
  patch.tese
  patch.frag
  patch_wire.frag
  patch_equal.tese=patch.tese:CUBIST_SPACING_EQUAL
  patch_capture.tese=patch.tese:CUBIST_CAPTURE
  patch_capture_equal.tese=patch.tese:CUBIST_CAPTURE,CUBIST_SPACING_EQUAL
  patch_bilinear_equal.tese=patch.tese:CUBIST_BILINEAR,CUBIST_SPACING_EQUAL)

set(CUBIST_SHADER_INCLUDE_DIRS
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/engine/include)
set(CUBIST_SHADER_OUT ${CMAKE_CURRENT_BINARY_DIR}/spirv)
set(CUBIST_SHADER_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${CUBIST_SHADER_OUT} ${CUBIST_SHADER_GEN}/cubist/shaders)

set(include_flags "")
foreach(dir IN LISTS CUBIST_SHADER_INCLUDE_DIRS)
  list(APPEND include_flags "-I${dir}")
endforeach()

set(spirv_files "")
foreach(entry IN LISTS CUBIST_SHADER_STAGES)
  set(define_flags "")
  if(entry MATCHES "^([^=]+)=([^:]+):(.+)$")
    set(stage ${CMAKE_MATCH_1})
    set(source ${CMAKE_MATCH_2})
    string(REPLACE "," ";" defines "${CMAKE_MATCH_3}")
    foreach(define IN LISTS defines)
      list(APPEND define_flags "-D${define}=1")
    endforeach()
  else()
    set(stage ${entry})
    set(source ${entry})
  endif()
  # glslang takes the stage from the extension of the file it reads, which a variant keeps.
  get_filename_component(stage_ext ${stage} LAST_EXT)
  get_filename_component(source_ext ${source} LAST_EXT)
  if(NOT stage_ext STREQUAL source_ext)
    message(FATAL_ERROR "shader variant ${stage} must keep the stage extension of ${source}")
  endif()
  set(spv ${CUBIST_SHADER_OUT}/${stage}.spv)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND Vulkan::glslangValidator -V --target-env vulkan1.0 ${include_flags} ${define_flags}
            --depfile ${spv}.d -o ${spv} ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    DEPFILE ${spv}.d
    COMMENT "glslang: ${stage}"
    VERBATIM)
  list(APPEND spirv_files ${spv})
endforeach()

set(embedded_header ${CUBIST_SHADER_GEN}/cubist/shaders/embedded.h)
set(embedded_source ${CUBIST_SHADER_GEN}/embedded.cpp)
add_custom_command(
  OUTPUT ${embedded_header} ${embedded_source}
  COMMAND ${CMAKE_COMMAND}
          "-DSPIRV_FILES=${spirv_files}"
          -DHEADER=${embedded_header} -DSOURCE=${embedded_source}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedSpirv.cmake
  DEPENDS ${spirv_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedSpirv.cmake
  COMMENT "Embedding SPIR-V"
  VERBATIM)

add_library(cubist_shaders STATIC ${embedded_source} ${embedded_header})
target_include_directories(cubist_shaders PUBLIC
  ${CUBIST_SHADER_GEN} ${CMAKE_CURRENT_SOURCE_DIR}/include)
# draw_interface.h uses GLM types on the C++ side.
target_link_libraries(cubist_shaders PUBLIC glm::glm)
cubist_target_warnings(cubist_shaders)

# The GLSL sources, for an engine that draws the patches itself: every stage file once
# (variants are the same file with defines), the interface headers, and the engine's C++/GLSL
# headers they include, so that one include folder compiles them all:
#   glslangValidator -V -I<prefix>/share/cubist/shaders/include <prefix>/share/cubist/shaders/patch.tese
set(stage_sources "")
foreach(entry IN LISTS CUBIST_SHADER_STAGES)
  string(REGEX REPLACE "^[^=]+=([^:]+):.*$" "\\1" source "${entry}")
  list(APPEND stage_sources ${CMAKE_CURRENT_SOURCE_DIR}/${source})
endforeach()
list(REMOVE_DUPLICATES stage_sources)
install(FILES ${stage_sources} DESTINATION ${CUBIST_SHADER_INSTALL_DIR} COMPONENT dev)
install(DIRECTORY include/ DESTINATION ${CUBIST_SHADER_INSTALL_DIR}/include COMPONENT dev)
install(FILES ${PROJECT_SOURCE_DIR}/engine/include/cubist/engine/patch_eval.h
              ${PROJECT_SOURCE_DIR}/engine/include/cubist/engine/displacement_sampling.h
              ${PROJECT_SOURCE_DIR}/engine/include/cubist/engine/paint_sampling.h
        DESTINATION ${CUBIST_SHADER_INSTALL_DIR}/include/cubist/engine COMPONENT dev)
