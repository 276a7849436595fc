#!/usr/bin/env bash
# tests/cli_import_tests.sh — `tileshade import-scene` end to end: exit codes, messages, no partial output,
# views, and render of the imported frame.
set -u
ts="$1"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
failures=0
check() {  # check "description" command...
  local what="$1"; shift
  if "$@"; then :; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}
fails_cleanly() {  # fails_cleanly OUTDIR PHRASE command...: non-zero exit, message, OUTDIR empty or absent
  local out="$1" phrase="$2"; shift 2
  local msg rc
  msg="$("$@" 2>&1 >/dev/null)"; rc=$?
  [ $rc -ne 0 ] || { echo "  expected failure, got exit 0: $*"; return 1; }
  [ -z "$(ls -A "$out" 2>/dev/null)" ] || { echo "  output left in $out: $(ls -A "$out")"; return 1; }
  printf '%s' "$msg" | grep -qF -- "$phrase" || { echo "  message lacks '$phrase': $msg"; return 1; }
  return 0
}

printf 'v -1 -1 -3\nv 1 -1 -3\nv 1 1 -3\nv -1 1 -3\nf 1 2 3\nf 1 3 4\n' > "$work/quad.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n' > "$work/oob.obj"
printf '{"asset":{"version":"2.0"},"meshes":[' > "$work/cut.gltf"

check "import-scene --help prints usage" bash -c "'$ts' import-scene --help | grep -q '^usage: tileshade import-scene'"
check "an out-of-range OBJ index fails, names the file, writes nothing" \
  fails_cleanly "$work/o1" "oob.obj" "$ts" import-scene "$work/oob.obj" --out "$work/o1"
check "a truncated glTF fails, names the file, writes nothing" \
  fails_cleanly "$work/o2" "cut.gltf" "$ts" import-scene "$work/cut.gltf" --out "$work/o2"
check "a missing model fails" fails_cleanly "$work/o3" "nothing.obj" "$ts" import-scene "$work/nothing.obj" --out "$work/o3"
check "a malformed --camera fails" fails_cleanly "$work/o4" "--camera" \
  "$ts" import-scene "$work/quad.obj" --out "$work/o4" --camera 0,0,0,0,0,-1,0,1
check "a bad --path fails" fails_cleanly "$work/o5" "--path" "$ts" import-scene "$work/quad.obj" --out "$work/o5" --views 2 --path spiral
check "import-scene writes one frame" "$ts" import-scene "$work/quad.obj" --out "$work/q" --width 16 --height 9 \
  --camera 0,0,0,0,0,-1,0,1,0,40 --lights 5 >/dev/null
check "the frame is a G-buffer and lights file" test -s "$work/q/gbuffer.exr" -a -s "$work/q/lights.json"
check "the imported frame renders" "$ts" render --gbuffer "$work/q/gbuffer.exr" --lights "$work/q/lights.json" --out "$work/q.exr" >/dev/null
check "render --scene DIR reads an imported directory" "$ts" render --scene "$work/q" --out "$work/q3.exr" >/dev/null
check "--views 3 writes view_000..view_002" bash -c "'$ts' import-scene '$work/quad.obj' --out '$work/v' --views 3 --width 8 --height 8 >/dev/null && test -s '$work/v/view_002/gbuffer.exr' && test ! -e '$work/v/view_003'"
check "the same input gives the same bytes" bash -c "'$ts' import-scene '$work/quad.obj' --out '$work/q2' --width 16 --height 9 --camera 0,0,0,0,0,-1,0,1,0,40 --lights 5 >/dev/null && cmp -s '$work/q/gbuffer.exr' '$work/q2/gbuffer.exr' && cmp -s '$work/q/lights.json' '$work/q2/lights.json'"

[ $failures -eq 0 ] && echo "all import-scene command-line checks passed"
exit $((failures > 0))
