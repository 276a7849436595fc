#!/usr/bin/env bash
# benchmarks/recording_cost_callgrind.sh — the frame recorder's cost in instructions, which a
# loaded machine cannot blur: Valgrind's callgrind counts the instructions of `tileshade render`
# with 1 and with 3 frames, recorder off and on (--record), per mode, on one worker; a frame's count is
# (I(3) - I(1)) / 2, so scene setup and output writing cancel. AVX2 kernels (Valgrind has no
# AVX-512); --smc-check=all because perm loads kernels into reused code memory.
#   usage: benchmarks/recording_cost_callgrind.sh [WIDTH HEIGHT]   (default 640 360)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exe="${TILESHADE:-$root/build/cli/tileshade}"
width="${1:-640}"; height="${2:-360}"
command -v valgrind >/dev/null || { echo "recording_cost_callgrind.sh: valgrind missing (apt-get install valgrind)" >&2; exit 1; }
[ -x "$exe" ] || { echo "recording_cost_callgrind.sh: $exe missing (scripts/build.sh --target tileshade)" >&2; exit 1; }
work="$(mktemp -d /tmp/tileshade-cgbench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
# instructions MODE REPEAT [EXTRA...]: total instructions of one render.
instructions() {
  local mode="$1" repeat="$2"; shift 2
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" --smc-check=all \
    "$exe" render --scene default --width "$width" --height "$height" --mode "$mode" --isa avx2 --workers 1 \
    --out "$work/f.exr" --repeat "$repeat" "$@" 2>&1 >/dev/null | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
echo "recording cost in instructions per frame (callgrind), default scene ${width}x${height}, 1 worker (a fixed tile order, so the overlay cache does the same work every run), avx2"
printf '%-6s %16s %16s %12s %9s\n' mode "off instr/frame" "on instr/frame" "added" "added %"
for mode in uber perm; do
  off1=$(instructions "$mode" 1); off3=$(instructions "$mode" 3)
  on1=$(instructions "$mode" 1 --record); on3=$(instructions "$mode" 3 --record)
  awk -v m="$mode" -v a="$off1" -v b="$off3" -v c="$on1" -v d="$on3" 'BEGIN {
    off = (b - a) / 2; on = (d - c) / 2;
    printf "%-6s %16.0f %16.0f %12.0f %+8.3f%%\n", m, off, on, on - off, 100 * (on - off) / off }'
done
