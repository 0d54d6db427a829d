#!/usr/bin/env bash
# cmake --install into a staging prefix (which asset_build_example then uses): every file a
# game needs is there, every header an installed header includes is installed too, the GLSL
# stages compile from the installed include folder alone, the installed baker runs, and
# nothing installed names the source or build tree (the prefix can move).
# install_tree_test.sh BUILD_DIR SOURCE_DIR STAGE GLSLANG_OR_EMPTY RUNTIME_ON_OFF
set -euo pipefail
build=$1 source=$2 stage=$3 glslang=$4 runtime=$5
fail() { echo "install_tree: $*" >&2; exit 1; }

rm -rf "$stage"
cmake --install "$build" --prefix "$stage" >/dev/null

expected=(bin/cubist-bake bin/cubist-paint lib/libcubist_engine.a
  lib/cmake/Cubist/CubistConfig.cmake lib/cmake/Cubist/CubistConfigVersion.cmake
  lib/cmake/Cubist/CubistTargets.cmake lib/cmake/Cubist/CubistBake.cmake
  include/cubist/engine/asset.h include/cubist/engine/acc_patches.h include/cubist/engine/version.h)
if [[ $runtime == ON ]]; then
  expected+=(bin/cubist-view bin/cubist-edit share/cubist/shaders/patch.tese share/cubist/shaders/include/cubist/shaders/patch_interface.h
             share/cubist/shaders/include/cubist/engine/patch_eval.h)
fi
for f in "${expected[@]}"; do
  [[ -f $stage/$f ]] || fail "$f is not installed"
done
# Every engine header in the source tree is installed (a new one cannot be forgotten).
for h in "$source"/engine/include/cubist/engine/*.h; do
  [[ -f $stage/include/cubist/engine/$(basename "$h") ]] || fail "include/cubist/engine/$(basename "$h") is not installed"
done

# Cubist's own includes in installed headers resolve inside the install.
check_includes() {  # check_includes INCLUDE_ROOT
  local root=$1 file inc
  while IFS= read -r file; do
    while IFS= read -r inc; do
      [[ -f $root/$inc ]] || fail "${file#$stage/} includes $inc, which is not installed under ${root#$stage/}"
    done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\(cubist\/[^"]*\)".*/\1/p' "$file")
  done < <(find "$root" -type f)
}
check_includes "$stage/include"
if [[ $runtime == ON ]]; then
  check_includes "$stage/share/cubist/shaders/include"
  if [[ -n $glslang ]]; then
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
    for f in "$stage"/share/cubist/shaders/*.{vert,tesc,tese,frag}; do
      "$glslang" -V --target-env vulkan1.0 -I"$stage/share/cubist/shaders/include" -o "$out/x.spv" "$f" >/dev/null ||
        fail "$(basename "$f") does not compile from the installed include folder"
    done
  fi
fi

# Relocatable: no installed text file names the trees it came from.
if grep -rlI -e "$source" -e "$build" "$stage" >/dev/null; then
  fail "installed files name the source or build tree: $(grep -rlI -e "$source" -e "$build" "$stage" | tr '\n' ' ')"
fi

"$stage/bin/cubist-bake" --help | grep -q -- "--mesh" || fail "the installed cubist-bake --help does not list --mesh"
echo "install_tree: $(find "$stage" -type f | wc -l) files under $stage"
