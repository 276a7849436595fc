#!/usr/bin/env bash
# Installs dependencies if missing, builds tileshade and runs the whole test suite (CTest); then the
# whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer; the renderer, overlay-cache
# and pipeline tests under ThreadSanitizer; and every fuzzer for a short bounded time (FUZZ_SECONDS,
# default 10 each; scripts/fuzz.sh runs them longer). This is what CI runs (.ci/run).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
extra="${CMAKE_ARGS:-}"
step() { echo "== $1 ($(date -u +%H:%M:%S)) =="; }
"$root/scripts/install_deps.sh"

step "Release build and the whole suite"
"$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure --no-tests=error -j2)
[ -d "$root/../shared/data/exr" ] ||
  echo "note: $root/../shared/data/exr is absent, so the third-party EXR corpus test was skipped" \
       "(CTest 'Skipped'); it runs when the corpus is beside the clone"

# The sanitizer trees reuse the Release tree's blob content cache (the kernels are not instrumented
# and compile to the same bytes), so they do not compile the embedded permutations again.
extra="$extra -DTILESHADE_BLOB_CACHE=$root/build/embedded_blobs/.cache"

step "the whole suite under ASan + UBSan"
# The watch tests (real compiles, probe children and inotify timing, run serially) are left to the
# Release run: instrumented, they spend their time in timeouts, not in tileshade's code, so this
# tree does not build them (TILESHADE_WATCH_TESTS=OFF).
BUILD_DIR="$root/build-asan" \
  CMAKE_ARGS="$extra -DTILESHADE_SANITIZE=ON -DTILESHADE_WATCH_TESTS=OFF -DCMAKE_BUILD_TYPE=Check" \
  "$root/scripts/build.sh"
# Every test but two (also left out of the ThreadSanitizer run below): the accuracy tests that render the default scene at every size with the
# double-precision reference (numerics, checked by the Release run) take minutes instrumented and
# timed out (300 s) on a loaded machine.
asan_skip='^pipeline:uber (exact specular matches the reference on the default scene at every size|spherical-Gaussian specular stays close to the reference.s SG mode)$'
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --output-on-failure --no-tests=error -j2 \
  -E "$asan_skip|^watch:")  # ^watch: as well, for a tree configured before the option existed

step "ThreadSanitizer: renderer, overlay cache, pipeline and perm tests"
# These tests render with several workers, in uber and perm mode, and compare the pictures; the
# command-line tool itself is not built here (its threads are the renderer's).
BUILD_DIR="$root/build-tsan" CMAKE_ARGS="$extra -DTILESHADE_TSAN=ON -DCMAKE_BUILD_TYPE=Check" \
  "$root/scripts/build.sh" --target pipeline_tests overlay_tests perm_tests
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
(cd "$root/build-tsan" && ctest --output-on-failure --no-tests=error -j2 -R '^(pipeline|overlay|perm):' -E "$asan_skip")
unset TSAN_OPTIONS

step "fuzzers, ${FUZZ_SECONDS:-10} s each"
FUZZ_BUILD_TYPE=Check CMAKE_ARGS="$extra" "$root/scripts/fuzz.sh" "${FUZZ_SECONDS:-10}"
step "done"
