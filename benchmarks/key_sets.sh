#!/usr/bin/env bash
# benchmarks/key_sets.sh — the key-set table: the default scene's profiled key set (exact specular,
# one ISA) built in full and with `build --max-keys N` for several N, then every catalog and the
# embedded (shipped) key set measured side by side, interleaved with uber, by
# `tileshade bench --key-sets`: keys per frame, blobs built, kernels, hit rate, frame time.
#   usage: benchmarks/key_sets.sh [FRAMES] [N...]     (default 15; N: 64 32 16 8 4)
#   WORK=DIR keeps the catalogs and their content cache there (default: a temporary directory)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exe="${TILESHADE:-$root/build/cli/tileshade}"
tool="${TILESHADE_BUILD:-$root/build/build_tools/tileshade-build}"
frames="${1:-15}"; shift || true
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(64 32 16 8 4)
isa="${ISA:-avx512}"
for x in "$exe" "$tool"; do [ -x "$x" ] || { echo "key_sets.sh: $x missing (scripts/build.sh)" >&2; exit 1; }; done
if [ -n "${WORK:-}" ]; then work="$WORK"; mkdir -p "$work"; else work="$(mktemp -d /tmp/tileshade-keysets.XXXXXX)"; trap 'rm -rf "$work"' EXIT; fi
build() {  # build OUT [--max-keys N]: quiet unless it fails
  local out="$1"; shift
  if ! "$tool" build --profile default --spec exact --isa "$isa" --out "$work/$out" --cache "$work/cache" -j 2 "$@" \
       >"$work/$out.log" 2>&1; then cat "$work/$out.log" >&2; exit 1; fi
  grep -E "after --max-keys|distinct canonical keys|compiled " "$work/$out.log" | sed "s/^/  $out: /" >&2
}
build all
list="embedded,$work/all"
for n in "${sizes[@]}"; do build "max$n" --max-keys "$n"; list="$list,$work/max$n"; done
"$exe" bench --scene default --frames "$frames" --key-sets "$list"
