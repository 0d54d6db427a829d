# The layering rule, checked twice: by what each target links (here, at configure time) and
# by what each source includes (tools/check-layers, as a test).
function(cubist_forbid_link target)
  if(NOT TARGET ${target})
    return()
  endif()
  get_target_property(libs ${target} LINK_LIBRARIES)
  foreach(forbidden ${ARGN})
    if(forbidden IN_LIST libs)
      message(FATAL_ERROR "layering: ${target} must not link ${forbidden} (see docs/design/architecture.md)")
    endif()
  endforeach()
endfunction()

cubist_forbid_link(cubist_engine cubist_baker cubist_runtime Vulkan::Vulkan embree glfw OpenImageIO::OpenImageIO)
cubist_forbid_link(cubist_baker cubist_runtime Vulkan::Vulkan glfw)
cubist_forbid_link(cubist_runtime cubist_baker embree OpenMeshCore cubist_editor)
cubist_forbid_link(cubist_baker cubist_editor)
# The painting library sits on the engine alone (the editor links it beside the runtime).
cubist_forbid_link(cubist_paint cubist_baker cubist_runtime cubist_editor Vulkan::Vulkan embree glfw OpenMeshCore)

add_test(NAME layering_includes COMMAND ${PROJECT_SOURCE_DIR}/tools/check-layers)
