# cubist_bake() and cubist_assets(): .cubist assets baked as steps of a CMake build
# (docs/asset-build.md). CubistConfig.cmake includes this file; it runs the target
# Cubist::bake.
#
#   cubist_bake(OUTPUT <asset.cubist>
#               MESH <mesh> [<morph target mesh>...]
#               [POLYCUBE <polycube.json>]
#               [STROKES <strokes.json>...]          # none, or one per MESH
#               [MORPH_WEIGHTS <NAME>=<file>...]
#               [REPORT <report.json>]
#               [HEAT_MAPS]                          # keep the heat maps (left out by default)
#               [OPTIONS <cubist-bake flag>...])     # e.g. --levels 4 --max-error 0.003
#   cubist_assets(TARGET <name> [ALL] [ASSETS <asset.cubist>...])
#
# Relative inputs are taken from the current source folder, relative outputs in the current
# build folder, as add_custom_command() does.

# One thread per bake and one bake per core keeps every core busy in a build of many assets
# with none of the bake's serial stretches left idle; when re-baking one asset at a time,
# raise CUBIST_BAKE_THREADS (CUBIST_BAKE_JOBS follows). The thread count never changes an
# asset's bytes.
set(CUBIST_BAKE_THREADS 1 CACHE STRING "Threads per cubist_bake() bake (cubist-bake --threads)")
set(CUBIST_BAKE_JOBS "" CACHE STRING
    "cubist_bake() bakes that Ninja runs at once; empty: the core count divided by CUBIST_BAKE_THREADS")
# The Ninja job pool every bake runs in; other steps as heavy as a bake may use it too. It is
# defined once per build, however often this file is included.
set(CUBIST_BAKE_POOL cubist_bake)

if(NOT CUBIST_BAKE_THREADS MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "CUBIST_BAKE_THREADS is '${CUBIST_BAKE_THREADS}'; give a whole number of threads, 1 or more")
endif()
if(CUBIST_BAKE_JOBS STREQUAL "")
  cmake_host_system_information(RESULT _cubist_cores QUERY NUMBER_OF_LOGICAL_CORES)
  math(EXPR _cubist_jobs "${_cubist_cores} / ${CUBIST_BAKE_THREADS}")
  if(_cubist_jobs LESS 1)
    set(_cubist_jobs 1)
  endif()
elseif(CUBIST_BAKE_JOBS MATCHES "^[1-9][0-9]*$")
  set(_cubist_jobs ${CUBIST_BAKE_JOBS})
else()
  message(FATAL_ERROR "CUBIST_BAKE_JOBS is '${CUBIST_BAKE_JOBS}'; give a whole number of bakes, 1 or more, or leave it empty")
endif()
get_property(_cubist_pools GLOBAL PROPERTY JOB_POOLS)
if(NOT _cubist_pools MATCHES "(^|;)${CUBIST_BAKE_POOL}=")
  set_property(GLOBAL APPEND PROPERTY JOB_POOLS ${CUBIST_BAKE_POOL}=${_cubist_jobs})
endif()
unset(_cubist_pools)

function(cubist_bake)
  cmake_parse_arguments(PARSE_ARGV 0 arg "HEAT_MAPS" "OUTPUT;POLYCUBE;REPORT" "MESH;STROKES;MORPH_WEIGHTS;OPTIONS")
  set(where "cubist_bake(OUTPUT ${arg_OUTPUT})")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "${where}: unknown arguments '${arg_UNPARSED_ARGUMENTS}'; it takes OUTPUT, MESH, "
                        "POLYCUBE, STROKES, MORPH_WEIGHTS, REPORT and OPTIONS")
  endif()
  if(NOT arg_OUTPUT)
    message(FATAL_ERROR "cubist_bake: OUTPUT is required (the .cubist asset to write)")
  endif()
  if(NOT arg_MESH)
    message(FATAL_ERROR "${where}: MESH is required (the dense mesh to bake)")
  endif()
  if(NOT TARGET Cubist::bake)
    message(FATAL_ERROR "${where}: there is no Cubist::bake target; call find_package(Cubist) first")
  endif()

  cmake_path(ABSOLUTE_PATH arg_OUTPUT BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}" NORMALIZE OUTPUT_VARIABLE output)
  cmake_path(GET output PARENT_PATH output_dir)
  set(inputs "")
  set(args "")

  set(meshes "")
  foreach(mesh IN LISTS arg_MESH)
    cmake_path(ABSOLUTE_PATH mesh BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE)
    list(APPEND meshes "${mesh}")
  endforeach()
  list(APPEND inputs ${meshes})
  list(APPEND args --mesh ${meshes})
  list(LENGTH meshes mesh_count)

  if(arg_POLYCUBE)
    cmake_path(ABSOLUTE_PATH arg_POLYCUBE BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE
               OUTPUT_VARIABLE polycube)
    list(APPEND inputs "${polycube}")
    list(APPEND args --polycube "${polycube}")
  elseif(arg_STROKES)
    message(FATAL_ERROR "${where}: STROKES needs the POLYCUBE the strokes were drawn on; give both, or neither")
  elseif(mesh_count GREATER 1)
    message(FATAL_ERROR "${where}: morph targets (a second MESH) need a POLYCUBE shared by all meshes")
  endif()

  if(arg_STROKES)
    list(LENGTH arg_STROKES strokes_count)
    if(NOT strokes_count EQUAL mesh_count)
      message(FATAL_ERROR "${where}: ${mesh_count} MESH but ${strokes_count} STROKES; give one strokes.json per "
                          "mesh, in the same order, or none")
    endif()
    set(strokes "")
    foreach(file IN LISTS arg_STROKES)
      cmake_path(ABSOLUTE_PATH file BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE)
      list(APPEND strokes "${file}")
    endforeach()
    list(APPEND inputs ${strokes})
    list(APPEND args --strokes ${strokes})
  endif()

  foreach(entry IN LISTS arg_MORPH_WEIGHTS)
    if(NOT entry MATCHES "^([^=]+)=(.+)$")
      message(FATAL_ERROR "${where}: MORPH_WEIGHTS '${entry}': give NAME=FILE (NAME a morph target's file stem)")
    endif()
    set(name "${CMAKE_MATCH_1}")
    set(file "${CMAKE_MATCH_2}")
    cmake_path(ABSOLUTE_PATH file BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE)
    list(APPEND inputs "${file}")
    list(APPEND args --morph-weights "${name}=${file}")
  endforeach()

  # Flags that name files or decide what is written: the bake's inputs and outputs are declared
  # by cubist_bake()'s own arguments, so that the build knows every file a bake reads or writes.
  set(reserved -o --output --report --mesh --polycube --strokes --morph-weights --threads
      --debug-dir --export-grid --export-base --export-dense --export-textures
      --check-inputs --polycube-only --cache-key --help --help-all)
  foreach(option IN LISTS arg_OPTIONS)
    string(REGEX REPLACE "=.*$" "" flag "${option}")
    if(flag MATCHES "^-o")  # -oFILE is -o FILE to the command line
      set(flag -o)
    endif()
    if(flag IN_LIST reserved)
      message(FATAL_ERROR "${where}: OPTIONS may not hold ${flag}: cubist_bake() declares every file a bake "
                          "reads or writes through its own arguments (MESH, POLYCUBE, STROKES, MORPH_WEIGHTS, "
                          "OUTPUT, REPORT) and sets the threads from CUBIST_BAKE_THREADS")
    endif()
  endforeach()

  # An asset build ships what it bakes: the heat maps (about as many bytes as the displacement)
  # are for looking at a bake, so they stay out unless asked for.
  if(NOT arg_HEAT_MAPS AND NOT "--no-heat-maps" IN_LIST arg_OPTIONS)
    list(APPEND arg_OPTIONS --no-heat-maps)
  endif()

  set(byproducts "")
  if(arg_REPORT)
    cmake_path(ABSOLUTE_PATH arg_REPORT BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}" NORMALIZE OUTPUT_VARIABLE report)
    list(APPEND byproducts "${report}")
    list(APPEND args --report "${report}")
  endif()

  # Without a polycube the bake makes one and writes it, with its strokes, beside the asset.
  # It never overwrites those files (they may hold a person's edits), so the build, which
  # owns them here, removes them first; only under the build tree, where no one edits.
  set(prepare "")
  if(NOT arg_POLYCUBE)
    cmake_path(GET output STEM LAST_ONLY stem)
    set(generated "${output_dir}/${stem}.polycube.json" "${output_dir}/${stem}.strokes.json")
    cmake_path(IS_PREFIX CMAKE_BINARY_DIR "${output}" NORMALIZE under_build)
    if(NOT under_build)
      message(FATAL_ERROR "${where}: without POLYCUBE the bake writes ${stem}.polycube.json and ${stem}.strokes.json "
                          "beside OUTPUT and the build replaces them at every bake; put OUTPUT under the build "
                          "folder (${CMAKE_BINARY_DIR}), or give the POLYCUBE and STROKES to bake with")
    endif()
    list(APPEND byproducts ${generated})
    set(prepare COMMAND ${CMAKE_COMMAND} -E rm -f ${generated})
  endif()

  cmake_path(RELATIVE_PATH output BASE_DIRECTORY "${CMAKE_BINARY_DIR}" OUTPUT_VARIABLE shown)
  add_custom_command(
    OUTPUT "${output}"
    BYPRODUCTS ${byproducts}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${output_dir}"
    ${prepare}
    COMMAND Cubist::bake ${args} -o "${output}" --threads ${CUBIST_BAKE_THREADS} ${arg_OPTIONS}
    DEPENDS ${inputs} "$<TARGET_FILE:Cubist::bake>"
    JOB_POOL cubist_bake
    COMMENT "Baking ${shown}"
    VERBATIM)
  set_property(DIRECTORY APPEND PROPERTY CUBIST_BAKED_ASSETS "${output}")
endfunction()

# A target that builds the given assets (default: every cubist_bake() of this folder so far).
# CMake hands a custom command's output only to targets of the same folder, so call it where
# the assets' cubist_bake() calls are.
function(cubist_assets)
  cmake_parse_arguments(PARSE_ARGV 0 arg "ALL" "TARGET" "ASSETS")
  if(NOT arg_TARGET)
    message(FATAL_ERROR "cubist_assets: TARGET is required (the name of the target that builds the assets)")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "cubist_assets(TARGET ${arg_TARGET}): unknown arguments '${arg_UNPARSED_ARGUMENTS}'; "
                        "it takes TARGET, ALL and ASSETS")
  endif()
  get_property(baked DIRECTORY PROPERTY CUBIST_BAKED_ASSETS)
  if(arg_ASSETS)
    set(assets "")
    foreach(asset IN LISTS arg_ASSETS)
      cmake_path(ABSOLUTE_PATH asset BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}" NORMALIZE)
      if(NOT asset IN_LIST baked)
        message(FATAL_ERROR "cubist_assets(TARGET ${arg_TARGET}): ${asset} is not the OUTPUT of a cubist_bake() "
                            "call in this folder (${CMAKE_CURRENT_SOURCE_DIR}) before it")
      endif()
      list(APPEND assets "${asset}")
    endforeach()
  else()
    set(assets ${baked})
  endif()
  if(NOT assets)
    message(FATAL_ERROR "cubist_assets(TARGET ${arg_TARGET}): no assets; call cubist_bake() first in this folder")
  endif()
  set(all "")
  if(arg_ALL)
    set(all ALL)
  endif()
  add_custom_target(${arg_TARGET} ${all} DEPENDS ${assets})
  set_target_properties(${arg_TARGET} PROPERTIES CUBIST_ASSETS "${assets}")
endfunction()
