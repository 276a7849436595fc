#!/usr/bin/env bash
# tests/embed_install_test.sh — installs this build tree into a temporary prefix, configures and
# builds examples/embed_render against the installed package alone (find_package(tileshade)), and
# checks that its frames are byte for byte the EXRs `tileshade render` writes for the same scene,
# in Permutations mode (its own embedded blobs) and in Ubershader mode; then builds
# examples/build_catalog (tileshade::build), which compiles a catalog from a key list at run time,
# and checks its frame too.
#   embed_install_test.sh BUILD_DIR SOURCE_DIR TILESHADE_EXE BLOB_CACHE
set -euo pipefail
build="$1"; root="$2"; ts="$3"; cache="$4"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
step() { echo "-- $*"; }

step "install into a temporary prefix"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" || { cat "$work/install.log"; exit 1; }
# The installed headers are the public ones only: nothing of the source tree is reachable from them.
[ -f "$work/prefix/include/tileshade/tileshade.h" ]
if grep -rhoE '#include "[^"]+"' "$work/prefix/include" | grep -v '"tileshade/'; then
  echo "FAIL: an installed header includes a header outside include/tileshade/"; exit 1
fi

step "configure and build the example against the installed package"
# A sanitizer tree's package carries its link options (the example needs the runtime); the blob
# cache is the tree's (TILESHADE_BLOB_CACHE), so the example's kernels are compiled once.
cmake -S "$root/examples/embed_render" -B "$work/example" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" -DTILESHADE_BLOB_CACHE="$cache" \
      >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/example" >"$work/example-build.log" 2>&1 || { cat "$work/example-build.log"; exit 1; }
example="$work/example/embed_render"

step "render one scene with tileshade and with the example"
"$ts" export-scene --out "$work/scene" --width 200 --height 136 --lights 160 --seed 5 >/dev/null
"$ts" render --scene "$work/scene" --out "$work/cli_perm.exr" >/dev/null
"$ts" render --scene "$work/scene" --mode uber --out "$work/cli_uber.exr" >/dev/null
"$example" "$work/scene/gbuffer.exr" "$work/scene/lights.json" "$work/api_perm.exr" | tee "$work/perm.txt"
# tileshade_add_permutations linked its blobs: 3 keys + 2 übershaders, for each ISA the CPU runs.
blobs="$(sed -n 's/.*, \([0-9]*\) blobs embedded,.*/\1/p' "$work/perm.txt")"
[ "${blobs:-0}" -ge 5 ] || { echo "FAIL: expected at least 5 embedded blobs, got '${blobs}'"; exit 1; }
"$example" "$work/scene/gbuffer.exr" "$work/scene/lights.json" "$work/api_uber.exr" --ubershader
cmp "$work/cli_perm.exr" "$work/api_perm.exr"
cmp "$work/cli_uber.exr" "$work/api_uber.exr"
# A bad input file gets the library's message naming it, and no output.
printf 'not an exr' >"$work/bad.exr"
if "$example" "$work/bad.exr" "$work/scene/lights.json" "$work/none.exr" 2>"$work/err.txt"; then
  echo "FAIL: a corrupt G-buffer was accepted"; exit 1
fi
grep -qF "$work/bad.exr" "$work/err.txt" || { echo "FAIL: message lacks the file name: $(cat "$work/err.txt")"; exit 1; }
[ ! -e "$work/none.exr" ]

step "build examples/build_catalog (tileshade::build) and build a catalog at run time"
cmake -S "$root/examples/build_catalog" -B "$work/builder" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure2.log" 2>&1 || { cat "$work/configure2.log"; exit 1; }
cmake --build "$work/builder" >"$work/builder-build.log" 2>&1 || { cat "$work/builder-build.log"; exit 1; }
# Two keys of the street scene, compiled from the installed master shader (through the tree's cache).
"$work/builder/build_catalog" "$work/scene/gbuffer.exr" "$work/scene/lights.json" "$work/api_built.exr" \
    "$work/built" "$cache" "MatStandard|LightPoint|DiffuseOnlyLights|Sky" \
    "MatStandard|LightPoint|LightSpot|DiffuseOnlyLights|SpecularLights|SpecularAlbedo" | tee "$work/built.txt"
grep -q "^built [0-9]* blobs" "$work/built.txt"
[ -f "$work/built/catalog.json" ] || { echo "FAIL: no catalog.json in the built directory"; exit 1; }
cmp "$work/cli_perm.exr" "$work/api_built.exr"
echo "embed: the installed package's examples wrote the same bytes as tileshade render (perm and uber, embedded and run-time built catalogs)"
