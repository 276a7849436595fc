#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/) into build-fuzz/ and runs each for SECONDS (default 20),
# one at a time, niced. Seeds: tests/fuzz/corpus/NAME/ (read-only); what a run learns goes to
# build-fuzz/corpus/NAME/; crashes go to build-fuzz/crashes/NAME/ and fail the script.
# usage: scripts/fuzz.sh [SECONDS] [NAME...]     (NAME: gbuffer_exr float_exr lights_json blob key catalog_index)
# FUZZ_BUILD_TYPE: CMake build type of a new build-fuzz/ (default RelWithDebInfo; CI uses Check, -O1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-20}"
shift || true
names=("$@")
[ ${#names[@]} -eq 0 ] && names=(gbuffer_exr float_exr lights_json blob key catalog_index)
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
if [ -z "${FUZZ_NO_BUILD:-}" ]; then  # FUZZ_NO_BUILD=1: run the harnesses already built
  BUILD_DIR="$build" CMAKE_ARGS="-DTILESHADE_FUZZ=ON -DCMAKE_BUILD_TYPE=${FUZZ_BUILD_TYPE:-RelWithDebInfo} ${CMAKE_ARGS:-}" \
    "$root/scripts/build.sh" --target fuzzers
fi
status=0
for name in "${names[@]}"; do
  seeds="$root/tests/fuzz/corpus/$name"
  corpus="$build/corpus/$name"
  crashes="$build/crashes/$name"
  mkdir -p "$corpus" "$crashes"
  case "$name" in
    gbuffer_exr|float_exr) max_len=65536 ;;
    lights_json|catalog_index) max_len=16384 ;;
    blob) max_len=8192 ;;
    *) max_len=256 ;;
  esac
  echo "== fuzz_$name for ${seconds}s =="
  # -rss_limit_mb / -malloc_limit_mb bound what one input may cost: a reader that allocates far
  # beyond its input is a finding. -timeout is generous: the fuzzer runs at nice 19 on a shared
  # machine and a starved process must not be reported as a hang. The full log: $build/fuzz_NAME.log.
  log="$build/fuzz_$name.log"
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      nice -n 19 "$build/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -max_len="$max_len" \
      -timeout=60 -rss_limit_mb=2560 -malloc_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$crashes/" "$corpus" "$seeds" > "$log" 2>&1; then
    grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$log" || true
  else
    tail -n 40 "$log"
    echo "fuzz_$name: FAILED (inputs in $crashes, log $log)"
    status=1
  fi
done
exit $status
