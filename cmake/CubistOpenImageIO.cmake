# cubist_openimageio: OpenImageIO for the baker (EXR export) and the runtime (PNG, goldens).
# Debian 12's OpenImageIO package config lists /usr/include/opencv4, which nothing installs,
# so linking OpenImageIO::OpenImageIO fails at generate time. Link its libraries directly;
# its headers are under /usr/include anyway.
find_package(OpenImageIO REQUIRED)
if(NOT TARGET cubist_openimageio)
  add_library(cubist_openimageio INTERFACE)
  target_link_libraries(cubist_openimageio INTERFACE
    $<TARGET_FILE:OpenImageIO::OpenImageIO> $<TARGET_FILE:OpenImageIO::OpenImageIO_Util>
    $<TARGET_NAME_IF_EXISTS:Imath::Imath>)
endif()
