#!/usr/bin/env bash
# benchmarks/compile_path.sh — seconds per blob of the two compile paths of build-one, with no
# cache (every run compiles): `driver` (one clang-19 driver run that compiles and links) and
# `staged` (clang -c, object check, ld.lld-19). Both include the preprocessing run that hashes the
# source. Runs alternate between the paths so machine noise hits both alike.
#   usage: benchmarks/compile_path.sh [ROUNDS]   (default 3; TOOL=path/to/tileshade-build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tool="${TOOL:-$root/build/build_tools/tileshade-build}"
rounds="${1:-3}"
[ -x "$tool" ] || { echo "compile_path.sh: $tool missing (scripts/build.sh --target tileshade-build)" >&2; exit 1; }
work="$(mktemp -d /tmp/tileshade-compilebench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
keys=$(grep -E '^[A-Za-z]' "$root/permutations/default_scene_keys.txt" | head -8)
declare -A total=([driver]=0 [staged]=0)
count=0
for r in $(seq "$rounds"); do
  for key in $keys; do
    for path in driver staged; do
      rm -rf "$work/out"
      t0=$(date +%s.%N)
      "$tool" build-one --key "$key" --isa avx512 --source "$root/master_shader/master_shader.c" \
        --include "$root" --out "$work/out" --compile-path "$path" >/dev/null
      t1=$(date +%s.%N)
      total[$path]=$(echo "${total[$path]} + $t1 - $t0" | bc -l)
    done
    count=$((count + 1))
  done
done
echo "compile path benchmark: $count blobs per path (8 default-scene keys x $rounds rounds), avx512, no cache, $(nproc) cores"
for path in driver staged; do
  printf '  %-7s %.3f s per blob (preprocess + compile + link + verify)\n' "$path" "$(echo "${total[$path]} / $count" | bc -l)"
done
