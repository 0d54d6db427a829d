#!/usr/bin/env bash
# cpack -G DEB from this build: two packages, cubist (the executables) and cubist-dev (the
# engine library, GLSL sources and CMake package). Checks that cubist's Depends cover every
# shared library its executables load, installs both (dpkg -i: their dependencies are the
# packages this build used, so already installed), runs the installed cubist-bake --help,
# builds the example's asset-info against the installed package, removes both (dpkg -r) and
# checks that none of their files is left and dpkg has forgotten them.
# Needs root and dpkg; otherwise it is skipped (exit 77).
# debian_package_test.sh BUILD_DIR EXAMPLE_DIR WORK_DIR NINJA
set -euo pipefail
build=$1 example=$2 work=$3 ninja=$4
fail() { echo "debian_package: $*" >&2; exit 1; }
skip() { echo "debian_package: skipped: $*"; exit 77; }

[[ $(id -u) == 0 ]] || skip "installing a package needs root"
for tool in dpkg dpkg-deb dpkg-query dpkg-shlibdeps cpack objdump; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (Debian: dpkg, dpkg-dev, binutils, cmake)"
done
installed() { [[ $(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null || true) != "" &&
                 $(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null) != not-installed ]]; }
for p in cubist cubist-dev; do
  installed "$p" && fail "$p is installed already (left by an earlier run?); remove it first: dpkg -r cubist-dev cubist"
done

rm -rf "$work"
mkdir -p "$work"
(cd "$build" && cpack -G DEB -B "$work/packages" >"$work/cpack.log") || { cat "$work/cpack.log"; fail "cpack failed"; }
version=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")
tools_deb=$(ls "$work"/packages/cubist_"$version"_*.deb)
dev_deb=$(ls "$work"/packages/cubist-dev_"$version"_*.deb)

# Depends, derived by dpkg-shlibdeps: each shared library the executables need is in a
# package it names.
depends=$(dpkg-deb -f "$tools_deb" Depends)
echo "cubist Depends: $depends"
names=$(sed 's/([^)]*)//g' <<<"$depends" | tr ',|' '\n\n' | tr -d ' ')  # one package name a line
mkdir -p "$work/unpacked"
dpkg-deb -x "$tools_deb" "$work/unpacked"
cache=$(ldconfig -p)
for exe in "$work"/unpacked/usr/bin/*; do
  for soname in $(objdump -p "$exe" | awk '$1 == "NEEDED" {print $2}'); do
    path=$(awk -v s="$soname" '$1 == s {print $NF}' <<<"$cache" | head -1)
    [[ -n $path ]] || fail "$(basename "$exe") needs $soname, which this machine does not have"
    owner=""
    for candidate in "$path" "$(readlink -f "$path")"; do  # merged /usr: dpkg may list either
      [[ -n $owner ]] || owner=$( (dpkg -S "$candidate" 2>/dev/null || true) | head -1 | cut -d: -f1)
    done
    [[ -n $owner ]] || fail "no Debian package owns $path ($soname)"
    grep -qxF "$owner" <<<"$names" ||
      fail "$(basename "$exe") needs $soname from $owner, which Depends does not name"
  done
done
dpkg-deb -f "$dev_deb" Depends | grep -q "cubist (= $version)" || fail "cubist-dev does not depend on its cubist"

# Install; from here on, whatever fails, the packages are removed again.
trap 'dpkg -r cubist-dev cubist >/dev/null 2>&1 || true' EXIT
dpkg -i "$tools_deb" "$dev_deb" >"$work/dpkg-install.log" 2>&1 || { cat "$work/dpkg-install.log"; fail "dpkg -i failed"; }
files=$(dpkg -L cubist cubist-dev | sort -u)

/usr/bin/cubist-bake --help | grep -q -- "--mesh" || fail "the installed cubist-bake --help does not list --mesh"
# The installed CMake package as a game uses it (from /usr, no prefix given): asset-info only.
cmake -S "$example" -B "$work/example" -G Ninja -DCMAKE_MAKE_PROGRAM="$ninja" -DCMAKE_BUILD_TYPE=Release \
  >"$work/example.log" 2>&1 || { cat "$work/example.log"; fail "find_package(Cubist) from the package failed"; }
grep -q "/usr/lib/cmake/Cubist" "$work/example/CMakeCache.txt" || fail "the example did not find the installed package"
"$ninja" -C "$work/example" asset-info >>"$work/example.log" 2>&1 || { cat "$work/example.log"; fail "asset-info did not build"; }

dpkg -r cubist-dev cubist >"$work/dpkg-remove.log" 2>&1 || { cat "$work/dpkg-remove.log"; fail "dpkg -r failed"; }
trap - EXIT
for p in cubist cubist-dev; do
  installed "$p" && fail "dpkg still lists $p after dpkg -r: $(dpkg-query -W -f='${db:Status-Abbrev}' "$p")"
done
left=""
while IFS= read -r f; do
  # Folders shared with other packages stay (/usr/bin); anything of Cubist's own must go.
  if [[ -f $f || -L $f ]] || { [[ -d $f ]] && [[ $f == *cubist* || $f == */Cubist ]]; }; then left+=" $f"; fi
done <<<"$files"
[[ -z $left ]] || fail "left behind after dpkg -r:$left"
echo "debian_package: built, installed, ran, removed: $(basename "$tools_deb") $(basename "$dev_deb")"
