#!/usr/bin/env bash
# benchmarks/permutation_build.sh — times the permutation build on the default scene's key set
# (`--profile default`, both specular modes), by the compile paths side by side (`inprocess`:
# clang's and lld's libraries on -j threads; `driver`: ninja + clang-19/ld.lld-19 processes; one
# `server` row: the libraries in a compile-server child per thread):
# cold for one ISA (avx2 interleaved by path, then avx512 in process), cold for both ISAs, no-op rebuilds, a rebuild after touching an
# include (content unchanged: cache hits), after a comment and after a real edit of an include.
# Wall and CPU (user + sys) seconds per row. Works on a scratch copy of master_shader/, so the
# tree is never touched.
#   usage: benchmarks/permutation_build.sh [-j N]      (TOOL=path/to/tileshade-build to override)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tool="${TOOL:-$root/build/build_tools/tileshade-build}"
jobs=2
[ "${1:-}" = "-j" ] && jobs="$2"
[ -x "$tool" ] || { echo "permutation_build.sh: $tool missing (scripts/build.sh --target tileshade-build)" >&2; exit 1; }
work="$(mktemp -d /tmp/tileshade-permbench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/src"
# A private copy of the tool and of its compiler module (found at <bin>/../lib/tileshade/, as
# installed): a concurrent rebuild of build/ must not swap them mid-run.
mkdir -p "$work/bin" "$work/lib/tileshade"
cp "$tool" "$work/bin/tileshade-build"
module="$(dirname "$tool")/libts_inprocess_compiler.so"
[ -f "$module" ] && cp "$module" "$work/lib/tileshade/"
tool="$work/bin/tileshade-build"
cp -r "$root/master_shader" "$work/src/master_shader"
include_file="$work/src/master_shader/shading_constants.h"
common=(--profile default --source "$work/src/master_shader/master_shader.c" --include "$work/src" -j "$jobs")

# run LABEL ARGS...: one build, timed; prints the wall time and the report's funnel counts.
run() {
  local label="$1"; shift
  if ! /usr/bin/time -f "%e %U %S" -o "$work/time" "$tool" build "${common[@]}" "$@" >"$work/log" 2>&1; then
    cat "$work/log" >&2
    exit 1
  fi
  local blobs hits compiled
  blobs=$(awk '/blobs \(keys x ISAs\)/ {print $5}' "$work/log")
  hits=$(awk '/cache hits/ {print $3}' "$work/log")
  compiled=$(awk '$1 == "compiled" && $2 ~ /^[0-9]+$/ {print $2}' "$work/log")
  printf '%-62s %7.2f s wall %7.2f s CPU   (%s blobs: %s compiled, %s cache hits)\n' "$label" \
    "$(awk '{print $1}' "$work/time")" "$(awk '{print $2 + $3}' "$work/time")" "$blobs" "$compiled" "$hits"
}

# sizes: the report's code-size lines of the last run.
sizes() {
  awk '/^code size per blob/ {f = 1; next} /^compile time per blob/ {f = 0}
       f {printf "    code size per blob, %s (bytes, min / median / max): %s / %s / %s\n", $1, $2, $4, $6}' "$work/log"
}

echo "permutation build benchmark: $(nproc) cores, -j $jobs, $(clang-19 --version | head -1)"
inproc=(--compile-path inprocess)
driver=(--compile-path driver)
run "cold, avx2, inprocess" --isa avx2 --out "$work/in1" "${inproc[@]}"
run "cold, avx2, driver" --isa avx2 --out "$work/dr1" "${driver[@]}"
run "cold, avx2, inprocess (again, interleaved)" --isa avx2 --out "$work/in2" "${inproc[@]}"
run "cold, avx2, driver (again, interleaved)" --isa avx2 --out "$work/dr2" "${driver[@]}"
run "cold, avx2, server (one compile-server child per -j thread)" --isa avx2 --out "$work/sv1" --compile-path server
sizes
run "cold, avx512, inprocess" --isa avx512 --out "$work/in512" "${inproc[@]}"
sizes
for f in "$work"/in1/*.bin; do  # the two paths built the same bytes
  cmp -s "$f" "$work/dr1/$(basename "$f")" || { echo "permutation_build.sh: $(basename "$f") differs between the paths" >&2; exit 1; }
  cmp -s "$f" "$work/sv1/$(basename "$f")" || { echo "permutation_build.sh: $(basename "$f") differs on the server path" >&2; exit 1; }
done
run "no-op rebuild, avx2, inprocess" --isa avx2 --out "$work/in1" "${inproc[@]}"
run "no-op rebuild, avx2, driver" --isa avx2 --out "$work/dr1" "${driver[@]}"
run "no-op rebuild, avx2, inprocess (again)" --isa avx2 --out "$work/in1" "${inproc[@]}"
run "no-op rebuild, avx2, driver (again)" --isa avx2 --out "$work/dr1" "${driver[@]}"
run "cold, avx2 + avx512, inprocess" --isa avx2,avx512 --out "$work/both" "${inproc[@]}"
touch "$include_file"
run "after touching shading_constants.h (same content), inprocess" --isa avx2,avx512 --out "$work/both" "${inproc[@]}"
printf '\n/* benchmark: a comment changes the file, not the preprocessed source */\n' >>"$include_file"
run "after adding a comment to it (same tokens), inprocess" --isa avx2,avx512 --out "$work/both" "${inproc[@]}"
printf 'typedef int ts_benchmark_edit_t;\n' >>"$include_file"
run "after a real edit of it (every key includes it), inprocess" --isa avx2,avx512 --out "$work/both" "${inproc[@]}"
