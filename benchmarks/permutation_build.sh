#!/usr/bin/env bash
# benchmarks/permutation_build.sh — times the permutation build on the default scene's key set
# (`--profile default`, both specular modes): cold for one ISA, cold for both ISAs, a no-op
# rebuild, a rebuild after touching an include (content unchanged: cache hits) and after a real
# edit of an include. Works on a scratch copy of master_shader/, so the tree is never touched.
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
# A private copy of the tool: a concurrent rebuild of build/ must not swap it mid-run.
cp "$tool" "$work/tileshade-build"
tool="$work/tileshade-build"
cp -r "$root/master_shader" "$work/src/master_shader"
include_file="$work/src/master_shader/shading_constants.h"
common=(--profile default --source "$work/src/master_shader/master_shader.c" --include "$work/src" -j "$jobs")

# run LABEL ARGS...: one build, timed; prints the wall time and the report's funnel counts.
run() {
  local label="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  if ! "$tool" build "${common[@]}" "$@" >"$work/log" 2>&1; then
    cat "$work/log" >&2
    exit 1
  fi
  t1=$(date +%s.%N)
  local blobs hits compiled
  blobs=$(awk '/blobs \(keys x ISAs\)/ {print $5}' "$work/log")
  hits=$(awk '/cache hits/ {print $3}' "$work/log")
  compiled=$(awk '$1 == "compiled" && $2 ~ /^[0-9]+$/ {print $2}' "$work/log")
  printf '%-58s %8.2f s   (%s blobs: %s compiled, %s cache hits)\n' "$label" \
    "$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')" "$blobs" "$compiled" "$hits"
}

# sizes: the report's code-size lines of the last run.
sizes() {
  awk '/^code size per blob/ {f = 1; next} /^compile time per blob/ {f = 0}
       f {printf "    code size per blob, %s (bytes, min / median / max): %s / %s / %s\n", $1, $2, $4, $6}' "$work/log"
}

echo "permutation build benchmark: $(nproc) cores, -j $jobs, $(clang-19 --version | head -1)"
run "cold build, --profile default, avx512 only" --isa avx512 --out "$work/one"
sizes
run "cold build, --profile default, avx2 + avx512" --isa avx2,avx512 --out "$work/both"
sizes
run "no-op rebuild (both ISAs)" --isa avx2,avx512 --out "$work/both"
touch "$include_file"
run "rebuild after touching shading_constants.h (same content)" --isa avx2,avx512 --out "$work/both"
printf '\n/* benchmark: a comment changes the file, not the preprocessed source */\n' >>"$include_file"
run "rebuild after adding a comment to it (same tokens)" --isa avx2,avx512 --out "$work/both"
printf 'typedef int ts_benchmark_edit_t;\n' >>"$include_file"
run "rebuild after a real edit of it (every key includes it)" --isa avx2,avx512 --out "$work/both"
