#!/usr/bin/env bash
# benchmarks/reload.sh — hot-reload timings of `tileshade watch` on a scratch copy of
# master_shader/: per edit kind, median and max over several edits of the time from the file
# event to: the debounced change (detect), the libclang scan, the übershader blob built and
# probed, the first frame rendered with it, and every key the frame uses rebuilt. Edit kinds:
# a fragment every key includes (shading_constants.h: the point attenuation bias), one material's term (translucent ambient:
# only keys with that material recompile), a comment only (0 compiles) and a revert (0 compiles).
# watch runs at its default frame interval (200 ms; INTERVAL=MS to change it): a new generation
# renders at once whatever the interval, so it does not delay the first frame, and frames of an
# unchanged picture do not take the cores from the compiles.
#   usage: [COMPILE_PATH=server|inprocess|driver] [INTERVAL=MS] benchmarks/reload.sh [EDITS_PER_KIND] [WIDTH HEIGHT]   (default 3, 320 180)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exe="${TILESHADE:-$root/build/cli/tileshade}"
edits="${1:-3}"; width="${2:-320}"; height="${3:-180}"
[ -x "$exe" ] || { echo "reload.sh: $exe missing (scripts/build.sh --target tileshade)" >&2; exit 1; }
work="$(mktemp -d /tmp/tileshade-reloadbench.XXXXXX)"
pid=""
cleanup() { [ -n "$pid" ] && kill -INT "$pid" 2>/dev/null && wait "$pid" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
trap "exit 130" INT TERM
cp -r "$root/master_shader" "$work/master_shader"
consts="$work/master_shader/shading_constants.h"
"$exe" watch --scene default --width "$width" --height "$height" --source "$work/master_shader" ${COMPILE_PATH:+--compile-path "$COMPILE_PATH"} \
  --cache "$work/cache" --interval "${INTERVAL:-200}" --quiet --rebuild-keys 65536 --stats "$work/stats.json" >"$work/log" 2>&1 &
pid=$!
done_count=0
wait_reload() {  # waits for the next "reload N done" line
  done_count=$((done_count + 1))
  for _ in $(seq 6000); do
    grep -q "reload $done_count done" "$work/log" && return 0
    kill -0 "$pid" 2>/dev/null || { cat "$work/log" >&2; exit 1; }
    sleep 0.1
  done
  echo "reload.sh: reload $done_count never finished" >&2; exit 1
}
# Warm up: the start-up build of every used key (a cold cache) is not part of any edit's figures.
for _ in $(seq 36000); do grep -q '"keys_pending": 0' "$work/stats.json" 2>/dev/null && break; sleep 0.1; done
sleep 1
# save FILE: write a temporary and rename it over FILE, as editors do.
save() { cp "$2" "$1.tmp~"; mv "$1.tmp~" "$1"; }
declare -a kinds
edit() {  # edit KIND FILE NEWCONTENT-FILE
  kinds+=("$1"); save "$2" "$3"; wait_reload; sleep 0.5
}
orig="$work/orig.h"; cp "$consts" "$orig"
for i in $(seq "$edits"); do
  sed "s/#define TS_ATT_BIAS 0.01/#define TS_ATT_BIAS 0.01$i/" "$orig" >"$work/e.h"
  edit "fragment every key includes" "$consts" "$work/e.h"
  edit "revert" "$consts" "$orig"
done
for i in $(seq "$edits"); do
  sed "s/#define TS_TRANSLUCENT_AMBIENT 0.05/#define TS_TRANSLUCENT_AMBIENT 0.0$((5 + i))/" "$orig" >"$work/e.h"
  edit "one material's term" "$consts" "$work/e.h"
  edit "revert" "$consts" "$orig"
done
for i in $(seq "$edits"); do
  { cat "$orig"; echo "/* comment $i */"; } >"$work/e.h"
  edit "comment only" "$consts" "$work/e.h"
done
kill -INT "$pid"; wait "$pid" || true; pid=""
echo "reload benchmark: tileshade watch --scene default --width $width --height $height, $edits edits per kind, $(nproc) cores"
grep "reload [0-9]* done" "$work/log" | sed 's/.*reload \([0-9]*\) done: detect \([0-9.]*\) s, scan \([0-9.]*\) s, uber \([0-9.]*\) s (build \([0-9.]*\) s, probe \([0-9.]*\) s), first frame \([0-9.-]*\)[ s]*, used keys \([0-9.-]*\)[ s]*, \([0-9]*\) compiles/\1 \2 \3 \4 \5 \6 \7 \8 \9/' >"$work/rows"
i=0
: >"$work/table"
while read -r n detect scan uber ubuild uprobe first keys compiles; do
  echo "${kinds[$i]}|$detect|$scan|$uber|$ubuild|$uprobe|$first|$keys|$compiles" >>"$work/table"; i=$((i + 1))
done <"$work/rows"
printf '%-28s %17s %17s %17s %17s %17s %17s %17s %9s\n' "edit kind (median / max s)" detect scan uber "uber build" "uber probe" "first frame" "used keys" compiles
for kind in "fragment every key includes" "one material's term" "comment only" "revert"; do
  awk -F'|' -v k="$kind" '
    function stat(col,   n, i, j, t, a) { n = 0; for (i = 1; i <= rows; ++i) a[++n] = v[i, col];
      for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
      return sprintf("%7.3f / %7.3f", (n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2), a[n]) }
    $1 == k { ++rows; for (c = 2; c <= 9; ++c) v[rows, c] = $c }
    END { if (rows) printf "%-28s %17s %17s %17s %17s %17s %17s %17s %9s\n", k " (" rows ")", stat(2), stat(3), stat(4), stat(5), stat(6), stat(7), stat(8), stat(9) }' "$work/table"
done
