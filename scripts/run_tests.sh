#!/usr/bin/env bash
# Installs dependencies if missing, builds tileshade and runs the whole test suite (CTest), then
# the format and robustness tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure --no-tests=error -j2)
echo "== format and robustness tests under ASan + UBSan =="
BUILD_DIR="$root/build-asan" CMAKE_ARGS="-DTILESHADE_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug" \
  "$root/scripts/build.sh" --target format_tests
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --output-on-failure --no-tests=error -j2 -R '^format:')
