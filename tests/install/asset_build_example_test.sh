#!/usr/bin/env bash
# examples/asset-build against the staged install (install_tree made it): the first build
# bakes both assets and asset-info reads them; a second build does nothing; touching one
# asset's strokes re-bakes that asset alone. Then cubist_bake() without a POLYCUBE re-bakes
# over the polycube and strokes it wrote, a morph target's mesh is an input like the others,
# and bad calls fail at configure time, by name.
# The inputs are copies, so that touching one leaves the checkout alone.
# asset_build_example_test.sh STAGE EXAMPLE_DIR CONTENT_DIR WORK_DIR NINJA
set -euo pipefail
stage=$1 example=$2 content=$3 work=$4 ninja=$5
fail() { echo "asset_build_example: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work/art/meshes"
for f in meshes/bunny-small.off bunny-small.polycube.json bunny-small.strokes.json \
         meshes/3holes.off 3holes.polycube.json 3holes.strokes.json; do
  cp "$content/$f" "$work/art/$f"
done

configure() {  # configure SOURCE BUILD [ARGS...]
  local src=$1 dir=$2
  shift 2
  cmake -S "$src" -B "$dir" -G Ninja -DCMAKE_MAKE_PROGRAM="$ninja" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_PREFIX_PATH="$stage" "$@"
}
build() {  # build DIR: ninja's output, also shown
  "$ninja" -C "$1" | tee /dev/stderr
}
bakes() { grep -c '] Baking ' <<<"$1" || true; }
nothing_to_do() {  # nothing_to_do DIR
  local out
  out=$("$ninja" -C "$1" -n)
  grep -q "ninja: no work to do" <<<"$out" || fail "$1 is not up to date after a build:"$'\n'"$out"
}

b=$work/build
configure "$example" "$b" -DART_DIR="$work/art" >/dev/null
out=$(build "$b")
[[ $(bakes "$out") == 2 ]] || fail "the first build should bake two assets"
info=$("$b/asset-info" "$b/assets/bunny-small.cubist" "$b/assets/3holes.cubist")
echo "$info"
grep -q "bunny-small.cubist: 200 faces" <<<"$info" || fail "asset-info: bunny-small should have 200 faces"
grep -q "3holes.cubist: 132 faces" <<<"$info" || fail "asset-info: 3holes should have 132 faces"
[[ $(grep -c "displaced (" <<<"$info") == 2 ]] || fail "asset-info evaluated no displaced point"
[[ -f $b/assets/bunny-small.report.json && -f $b/assets/3holes.report.json ]] || fail "a REPORT was not written"

# Nothing changed: nothing to do, twice over (ninja -n, then a real build).
nothing_to_do "$b"
out=$(build "$b")
[[ $(bakes "$out") == 0 ]] || fail "the second build re-baked"

# One input touched: that asset alone, and the other one's file untouched.
before=$(stat -c %Y.%y "$b/assets/bunny-small.cubist")
touch "$work/art/3holes.strokes.json"
out=$(build "$b")
[[ $(bakes "$out") == 1 ]] || fail "touching one input should re-bake exactly one asset"
grep -q "Baking assets/3holes.cubist" <<<"$out" || fail "the touched input's asset (3holes) was not the one re-baked"
[[ $(stat -c %Y.%y "$b/assets/bunny-small.cubist") == "$before" ]] || fail "bunny-small.cubist was rewritten"
nothing_to_do "$b"

# Without a POLYCUBE: the bake writes NAME.polycube.json and NAME.strokes.json beside the asset
# (BYPRODUCTS) and refuses to overwrite them, so the build must clear them for a re-bake.
auto=$work/automatic
mkdir -p "$auto"
cat >"$auto/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.25)
project(CubistAutomatic NONE)
find_package(Cubist REQUIRED)
# HEAT_MAPS keeps the heat maps that a build's assets otherwise leave out.
cubist_bake(OUTPUT auto.cubist REPORT auto.json MESH "$work/art/meshes/bunny-small.off" HEAT_MAPS
  OPTIONS --levels 2 --base-faces 100)
# A morph target: a second MESH with its STROKES, named by its file's stem.
cubist_bake(OUTPUT morph.cubist REPORT morph.json
  MESH "$work/art/meshes/bunny-small.off" "$work/art/meshes/bunny-copy.off"
  POLYCUBE "$work/art/bunny-small.polycube.json"
  STROKES "$work/art/bunny-small.strokes.json" "$work/art/bunny-small.strokes.json"
  OPTIONS --levels 2)
cubist_assets(TARGET assets ALL)
EOF
cp "$work/art/meshes/bunny-small.off" "$work/art/meshes/bunny-copy.off"
configure "$auto" "$auto/build" >/dev/null
out=$(build "$auto/build")
[[ $(bakes "$out") == 2 ]] || fail "the automatic and the morph bake did not both run"
for f in auto.cubist auto.json auto.polycube.json auto.strokes.json morph.cubist morph.json; do
  [[ -f $auto/build/$f ]] || fail "the bakes did not write $f"
done
heat_maps() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["cache"]["options"]["heat_maps"])' "$1"; }
[[ $(heat_maps "$auto/build/morph.json") == False ]] || fail "a cubist_bake() asset kept its heat maps without HEAT_MAPS"
[[ $(heat_maps "$auto/build/auto.json") == True ]] || fail "HEAT_MAPS did not keep the heat maps"
grep -q '"name": "bunny-copy"' "$auto/build/morph.json" || fail "morph.json names no morph target bunny-copy"
touch "$work/art/meshes/bunny-small.off"   # an input of both
out=$(build "$auto/build")
[[ $(bakes "$out") == 2 ]] || fail "the automatic bake did not re-bake over its own polycube and strokes"
touch "$work/art/meshes/bunny-copy.off"    # the morph target's alone
out=$(build "$auto/build")
{ [[ $(bakes "$out") == 1 ]] && grep -q "Baking morph.cubist" <<<"$out"; } ||
  fail "touching the morph target's mesh should re-bake its asset alone"
nothing_to_do "$auto/build"

# Calls that would hide a file from the build fail at configure time, saying why.
bad=$work/bad
mkdir -p "$bad"
expect_refused() {  # expect_refused PHRASE CALL
  cat >"$bad/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.25)
project(CubistBad NONE)
find_package(Cubist REQUIRED)
$2
EOF
  rm -rf "$bad/build"
  if out=$(configure "$bad" "$bad/build" 2>&1); then fail "configure accepted: $2"; fi
  # CMake wraps its messages: compare on one line.
  tr -s ' \n' '  ' <<<"$out" | grep -qF "$1" || fail "configure refused '$2' without saying '$1':"$'\n'"$out"
}
mesh=$work/art/meshes/bunny-small.off
expect_refused "OPTIONS may not hold --report" "cubist_bake(OUTPUT a.cubist MESH $mesh OPTIONS --report r.json)"
expect_refused "OPTIONS may not hold --export-dense" "cubist_bake(OUTPUT a.cubist MESH $mesh OPTIONS --export-dense=d.obj)"
expect_refused "STROKES needs the POLYCUBE" "cubist_bake(OUTPUT a.cubist MESH $mesh STROKES $work/art/bunny-small.strokes.json)"
expect_refused "put OUTPUT under the build folder" "cubist_bake(OUTPUT $work/art/a.cubist MESH $mesh)"
expect_refused "is not the OUTPUT of a cubist_bake" "cubist_assets(TARGET assets ASSETS nowhere.cubist)"
echo "asset_build_example: all checks passed"
