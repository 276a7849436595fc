#!/usr/bin/env bash
# Configures (once) and builds tileshade into build/ (or $BUILD_DIR); extra args go to cmake --build.
# Builds are serialised with a lock so two never run at once on a 2-core machine.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
# The lock lives in the user's own directory, not at a fixed name in world-writable /tmp (which
# another user could pre-create, or point elsewhere); opened for append, so it never truncates.
lock_dir="${XDG_RUNTIME_DIR:-${HOME:-/tmp}/.cache}"
mkdir -p "$lock_dir"
exec 9>>"$lock_dir/tileshade-build.lock"
if ! flock -n 9; then  # another build runs: wait, and say how long (CI timings include it)
  waited_from=$(date +%s)
  flock 9
  echo "build.sh: waited $(( $(date +%s) - waited_from )) s for the build lock" >&2
fi
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-} >/dev/null
fi
cmake --build "$build" "$@"
