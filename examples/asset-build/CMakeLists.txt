# A game's asset build in miniature (docs/asset-build.md): an installed Cubist found with
# find_package, two sample meshes baked into .cubist assets as build steps, and a program
# that reads them with Cubist::engine.
#
#   cmake -S examples/asset-build -B build/asset-build -G Ninja -DCMAKE_PREFIX_PATH=<Cubist's prefix>
#   cmake --build build/asset-build
#   build/asset-build/asset-info build/asset-build/assets/*.cubist
cmake_minimum_required(VERSION 3.25)
project(CubistAssetBuildExample LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Cubist 0.1 REQUIRED)

# The art: Cubist's sample content unless told otherwise (its CI test bakes a copy, so that
# touching an input leaves the checkout alone).
set(ART_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../content" CACHE PATH "folder with the meshes, polycubes and strokes")

# --levels 3: a quick bake (an 8x8 grid per base face); leave it out for the default 5.
cubist_bake(OUTPUT assets/bunny-small.cubist
  MESH ${ART_DIR}/meshes/bunny-small.off
  POLYCUBE ${ART_DIR}/bunny-small.polycube.json
  STROKES ${ART_DIR}/bunny-small.strokes.json
  REPORT assets/bunny-small.report.json
  OPTIONS --levels 3)
cubist_bake(OUTPUT assets/3holes.cubist
  MESH ${ART_DIR}/meshes/3holes.off
  POLYCUBE ${ART_DIR}/3holes.polycube.json
  STROKES ${ART_DIR}/3holes.strokes.json
  REPORT assets/3holes.report.json
  OPTIONS --levels 3)
cubist_assets(TARGET assets ALL)

add_executable(asset-info asset_info.cpp)
target_link_libraries(asset-info PRIVATE Cubist::engine)
