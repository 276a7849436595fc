#!/usr/bin/env bash
# tests/cli_tests.sh — end-to-end checks of the tileshade command line: --help, exit codes, no
# partial output on bad input, export -> render -> compare on a small scene.
set -u
ts="$1"; root="$2"; sanitized="${3:-0}"  # 1: a sanitizer build (no address-space limits)
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
failures=0; checks=0
check() {  # check "description" command...
  local what="$1"; shift
  checks=$((checks + 1))
  if "$@"; then :; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}
fails_cleanly() {  # fails_cleanly OUTFILE PHRASE command...: non-zero exit, message, no OUTFILE
  local out="$1" phrase="$2"; shift 2
  local msg rc
  msg="$("$@" 2>&1 >/dev/null)"; rc=$?
  [ $rc -ne 0 ] || { echo "  expected failure, got exit 0: $*"; return 1; }
  [ ! -e "$out" ] || { echo "  output $out exists after failure"; return 1; }
  ls -A "$(dirname "$out")" 2>/dev/null | grep -q '\.tmp[-.]' && { echo "  temporary file left behind"; return 1; }
  printf '%s' "$msg" | grep -qF -- "$phrase" || { echo "  message lacks '$phrase': $msg"; return 1; }
  return 0
}

for c in render export-scene compare bench report error-report math-accuracy; do
  check "$c --help exits 0 and prints usage" bash -c "'$ts' $c --help | grep -q '^usage: tileshade $c'"
done
check "top-level --help lists commands" bash -c "'$ts' --help | grep -q 'render'"
check "unknown command fails" bash -c "! '$ts' frobnicate 2>/dev/null"

# A corrupt EXR made here (EXR magic and version, then garbage), so the check needs only the repository.
bad="$work/invalid.exr"
printf 'v/1\001\002\000\000\000garbage, not a header' > "$bad"
check "render rejects a corrupt EXR, names it, writes nothing" \
  fails_cleanly "$work/o1.exr" "invalid.exr" "$ts" render --gbuffer "$bad" --lights /dev/null --out "$work/o1.exr"
echo '{"lights":[{"type":"laser","position":[0,0,0],"color":[1,1,1],"intensity":1,"radius":1}]}' > "$work/bad.json"
check "export-scene writes a small scene" "$ts" export-scene --out "$work/s" --width 37 --height 23 --lights 50 >/dev/null
check "export-scene --num-lights N writes the same bytes as --lights N" bash -c "'$ts' export-scene --out '$work/s2' --width 37 --height 23 --num-lights 50 >/dev/null && cmp -s '$work/s/lights.json' '$work/s2/lights.json' && cmp -s '$work/s/gbuffer.exr' '$work/s2/gbuffer.exr' && python3 -c \"import json; assert len(json.load(open('$work/s2/lights.json'))['lights']) == 50\""
check "export-scene refuses --num-lights with --lights, writing nothing" \
  fails_cleanly "$work/both/lights.json" "not both" "$ts" export-scene --out "$work/both" --num-lights 5 --lights 6
printf 'v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n' > "$work/quad.obj"
check "import-scene --num-lights N places the same N lights as --lights N" bash -c "'$ts' import-scene '$work/quad.obj' --out '$work/i1' --width 16 --height 16 --num-lights 4 >/dev/null && '$ts' import-scene '$work/quad.obj' --out '$work/i2' --width 16 --height 16 --lights 4 >/dev/null && cmp -s '$work/i1/lights.json' '$work/i2/lights.json' && python3 -c \"import json; assert len(json.load(open('$work/i1/lights.json'))['lights']) == 4\""
check "render rejects an unknown light type, names file and light" \
  fails_cleanly "$work/o2.exr" "bad.json" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/bad.json" --out "$work/o2.exr"
check "render rejects an unknown option" fails_cleanly "$work/o3.exr" "--frobs" "$ts" render --frobs --out "$work/o3.exr"
check "render rejects a bad --workers value" fails_cleanly "$work/o4.exr" "--workers" "$ts" render --workers -3 --out "$work/o4.exr"
check "render of an exported scene succeeds" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/s/lights.json" --mode reference --out "$work/r.exr" --stats "$work/r.json"
check "render writes stats JSON" grep -q '"lit_light_pixels"' "$work/r.json"
check "render --preview writes a PNG" bash -c "'$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --out '$work/p.exr' --preview '$work/p.png' >/dev/null && head -c 8 '$work/p.png' | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a'"
check "render defaults to perm mode" bash -c "'$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --out '$work/m.exr' --stats '$work/m.json' >/dev/null && grep -q '\"mode\": \"perm\"' '$work/m.json'"
check "render --attenuation-cutoff changes the image and the stats record both approximations" bash -c "'$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --mode uber --out '$work/x0.exr' >/dev/null && '$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --mode uber --attenuation-cutoff 0.1 --cone-max-nl 0.05 --out '$work/x1.exr' --stats '$work/x1.json' >/dev/null && '$ts' compare '$work/x0.exr' '$work/x1.exr' | grep -qE '^differing pixels +[1-9]' && python3 -c \"import json; a = json.load(open('$work/x1.json'))['approximations']; assert a == {'attenuation_cutoff': 0.1, 'normal_cone_max_nl': 0.05}, a\""
check "render rejects --cone-max-nl 1 (the range is [0, 1))" fails_cleanly "$work/x2.exr" "--cone-max-nl: expected a number in [0, 1)" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/s/lights.json" --cone-max-nl 1 --out "$work/x2.exr"
check "render refuses an approximation of the reference" fails_cleanly "$work/x3.exr" "--mode reference stays exact" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/s/lights.json" --mode reference --attenuation-cutoff 0.01 --out "$work/x3.exr"
check "render --disable rejects an unknown optimisation and lists every flag of optimisations.def" fails_cleanly "$work/d0.exr" "in --disable (sky-skip, att-skip, lut, diffuse-fast, normal-cone, lobe-skip, all" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/s/lights.json" --disable lobe-skip,frob --out "$work/d0.exr"
check "render --disable switches off every flag it lists, and --stats records them" bash -c "flags=\$('$ts' render --help | sed -n 's/.*--disable LIST .*what each does): //p' | tr -d ' ') && [ -n \"\$flags\" ] && '$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --mode uber --disable \"\$flags\" --out '$work/d1.exr' --stats '$work/d1.json' >/dev/null && python3 -c \"import json, sys; d = json.load(open('$work/d1.json'))['disabled_optimisations']; assert ','.join(d) == sys.argv[1], (d, sys.argv[1])\" \"\$flags\""
check "render --disable all switches off the same flags as naming each" bash -c "'$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --mode uber --disable all --out '$work/d2.exr' --stats '$work/d2.json' >/dev/null && python3 -c \"import json; a = json.load(open('$work/d1.json'))['disabled_optimisations']; b = json.load(open('$work/d2.json'))['disabled_optimisations']; assert a == b and len(b) >= 6, (a, b)\""
check "render --disable help describes every flag, exits 0 and renders nothing" bash -c "'$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --disable help --out '$work/d3.exr' > '$work/d3.txt' && [ ! -e '$work/d3.exr' ] && for f in \$('$ts' render --help | sed -n 's/.*--disable LIST .*what each does): //p' | tr ',' ' '); do grep -qE \"^  \$f +[^ ]\" '$work/d3.txt' || { echo \"no line for \$f\"; exit 1; }; done && grep -q 'without it: .*(the same bits)' '$work/d3.txt'"
check "render --report says how much of the printed frame time the recorder's per-pixel passes took and which ran, and --stats records it below the frame time" bash -c "line=\$('$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --mode uber --report '$work/rp.html' --stats '$work/rp.json' --out '$work/rp.exr' | grep '^wrote $work/rp.exr') && printf '%s' \"\$line\" | grep -q 'of which .* ms the recorder.s per-pixel passes (light count))\$' && python3 -c \"import json; d = json.load(open('$work/rp.json')); p = d['recording']['debug_pass_seconds']; assert 0 < p < d['frame_seconds'], (p, d['frame_seconds'])\" && ! '$ts' render --gbuffer '$work/s/gbuffer.exr' --lights '$work/s/lights.json' --mode uber --out '$work/rq.exr' | grep -q 'of which'"
check "render --disable help inside a list is refused with a message, no output" fails_cleanly "$work/d4.exr" "--disable help stands alone" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/s/lights.json" --disable lut,help --out "$work/d4.exr"
check "watch --disable help prints the optimisations and exits 0" bash -c "'$ts' watch --disable help | grep -qE '^  lobe-skip +[^ ]'"
check "a misspelt command, option, optimisation and light field each get the name meant" bash -c "'$ts' rendr 2>&1 | grep -qF \"unknown command 'rendr' (did you mean 'render'?)\" && '$ts' render --repet 2 2>&1 | grep -qF 'unknown option --repet (did you mean --repeat?)' && '$ts' render --disable lobskip 2>&1 | grep -qF \"(did you mean 'lobe-skip'?)\""
printf '{"lights":[{"type":"point","position":[0,0,0],"color":[1,1,1],"intensty":1,"radius":1}]}' > "$work/typo.json"
check "render names the lights field a typo meant, writes nothing" fails_cleanly "$work/t1.exr" "field 'intensty': unknown field (did you mean 'intensity'?)" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/typo.json" --out "$work/t1.exr"
check "compare of an image with itself reports 0 differing pixels" \
  bash -c "'$ts' compare '$work/r.exr' '$work/r.exr' --json | grep -q '\"differing_pixels\": 0'"
check "compare --flip of an image with itself reports FLIP 0 and writes the map" bash -c "'$ts' compare '$work/r.exr' '$work/r.exr' --flip --json --flip-map '$work/flip.png' | grep -q '\"hdr_flip_mean\": 0,' && [ -s '$work/flip.png' ]"
check "compare --flip-map and --flip-hdr-map naming one file fail with no output" fails_cleanly "$work/same.png" "same file" "$ts" compare "$work/r.exr" "$work/r.exr" --flip-map "$work/same.png" --flip-hdr-map "$work/same.png"
check "error-report without --out fails" fails_cleanly "$work/nothing" "--out DIR is required" "$ts" error-report
check "compare refuses different sizes" bash -c "'$ts' export-scene --out '$work/t' --width 8 --height 8 --lights 3 >/dev/null && '$ts' render --gbuffer '$work/t/gbuffer.exr' --lights '$work/t/lights.json' --out '$work/t.exr' >/dev/null && ! '$ts' compare '$work/r.exr' '$work/t.exr' 2>/dev/null"

check "bench --scaling prints one row per cell within the caps" bash -c "'$ts' bench --scaling --scaling-max-pixels 230400 --scaling-max-lights 256 --frames 1 | grep -cE '^360p +256 ' | grep -qx 1"
check "bench --scaling rejects a cap below 1" fails_cleanly "$work/none" "--scaling-max-lights" "$ts" bench --scaling --scaling-max-lights 0
check "bench --key-sets prints the embedded set's row with no pixel differing from uber" bash -c \
  "'$ts' bench --scene default --width 160 --height 96 --num-lights 64 --frames 1 --key-sets embedded | grep -E '^embedded ' | grep -qE ' 0\$'"
check "bench --key-sets names a catalog it cannot read" fails_cleanly "$work/none" "$work/no-such-catalog" "$ts" bench --scene default --width 160 --height 96 --frames 1 --key-sets "embedded,$work/no-such-catalog"

# tileshade scan: the master shader's PERM_* macros against the feature table.
check "scan --help exits 0 and prints usage" bash -c "'$ts' scan --help | grep -q '^usage: tileshade scan'"
check "scan of the real master shader exits 0" bash -c "'$ts' scan >/dev/null 2>&1"
mkdir -p "$work/scan" && cp -r "$root/master_shader" "$work/scan/" &&
  sed -i '0,/#if PERM_MAT_SKIN/s//#if PERM_MATERAIL_SKIN/' "$work/scan/master_shader/surface.inc"
scan_line="$(grep -n '#if PERM_MATERAIL_SKIN' "$work/scan/master_shader/surface.inc" | head -1 | cut -d: -f1)"
check "scan of a typo copy exits 1 naming file:line and the suggestion" bash -c "
  msg=\"\$('$ts' scan --source '$work/scan/master_shader/master_shader.c' 2>&1 >/dev/null)\"; rc=\$?
  [ \$rc -eq 1 ] && printf '%s' \"\$msg\" | grep -q 'master_shader/surface.inc:$scan_line:5: error: PERM_MATERAIL_SKIN .*did you mean PERM_MAT_SKIN'"
check "scan --json reports the undeclared macro" bash -c "'$ts' scan --source '$work/scan/master_shader/master_shader.c' --json 2>/dev/null | grep -q '\"macro\": \"PERM_MATERAIL_SKIN\"'"

check "render removes its outputs when a later one fails (bad --preview path)" \
  fails_cleanly "$work/o5.exr" "nonexistent" "$ts" render --gbuffer "$work/s/gbuffer.exr" --lights "$work/s/lights.json" --out "$work/o5.exr" --stats "$work/o5.json" --preview "$work/nonexistent/x.png"
check "render --stats is removed too when the preview fails" test ! -e "$work/o5.json"
printf 'old stats' > "$work/old.json"
check "render keeps an existing --stats file when the EXR output fails" \
  fails_cleanly "/nonexistent/x.exr" "/nonexistent" "$ts" render --scene default --width 16 --height 16 --num-lights 4 --stats "$work/old.json" --out /nonexistent/x.exr
check "the old stats file is untouched" bash -c "[ \"\$(cat '$work/old.json')\" = 'old stats' ]"
check "render refuses --out and --stats naming the same file" \
  fails_cleanly "$work/same.exr" "same file" "$ts" render --scene default --width 16 --height 16 --num-lights 4 --out "$work/same.exr" --stats "$work/same.exr"
check "render refuses a default-scene size no writer accepts before generating it" \
  fails_cleanly "$work/big.exr" "cannot write a G-buffer of size 16384x4097" "$ts" render --scene default --width 16384 --height 4097 --out "$work/big.exr"
check "export-scene refuses a size the G-buffer writer cannot write, writing nothing" \
  fails_cleanly "$work/big/gbuffer.exr" "16384x4097" "$ts" export-scene --out "$work/big" --width 16384 --height 4097
mkdir -p "$work/loop" && ln -s loop.bin "$work/loop/loop.bin"
check "render with a symlink loop in the catalog directory fails with a message, not an abort" bash -c "
  msg=\"\$('$ts' render --scene default --width 16 --height 16 --num-lights 4 --permutations '$work/loop' --out '$work/loop.exr' 2>&1)\"; rc=\$?
  [ \$rc -eq 1 ] && [ -n \"\$msg\" ] && [ ! -e '$work/loop.exr' ]"
if [ "$sanitized" != 1 ]; then
  check "running out of memory ends with 'tileshade: out of memory' and exit 1, not an abort" bash -c "
    msg=\"\$(ulimit -v 300000; '$ts' render --scene default --width 8192 --height 8192 --num-lights 4 --out '$work/oom.exr' 2>&1)\"; rc=\$?
    [ \$rc -eq 1 ] && printf '%s' \"\$msg\" | grep -q '^tileshade: out of memory' && [ ! -e '$work/oom.exr' ]"
fi
check "an option never takes the next option as its value" fails_cleanly "$work/--help" "needs a value" "$ts" render --out --help

# Recording outputs (docs/visualisation.md): bad combinations fail before rendering, leave nothing.
sg="$work/s/gbuffer.exr"; sl="$work/s/lights.json"
check "render --report to an unwritable path fails, leaves no output" \
  fails_cleanly "$work/nodir/r.html" "nodir" "$ts" render --gbuffer "$sg" --lights "$sl" --out "$work/o6.exr" --report "$work/nodir/r.html"
check "  ... and no --out either" test ! -e "$work/o6.exr"
check "render --report and --debug-exr at the same path fails, leaves no output" \
  fails_cleanly "$work/same.out" "same file" "$ts" render --gbuffer "$sg" --lights "$sl" --out "$work/o7.exr" --report "$work/same.out" --debug-exr "$work/same.out"
check "  ... and no --out either" test ! -e "$work/o7.exr"
check "render --report with --mode reference fails (no tiles), leaves no output" \
  fails_cleanly "$work/r8.html" "no tiles" "$ts" render --gbuffer "$sg" --lights "$sl" --mode reference --out "$work/o8.exr" --report "$work/r8.html"
check "  ... and no --out either" test ! -e "$work/o8.exr"
check "render --out and --report at the same path fails" \
  fails_cleanly "$work/o9.exr" "same file" "$ts" render --gbuffer "$sg" --lights "$sl" --out "$work/o9.exr" --report "$work/o9.exr"
check "render --validate-rate outside (0, 1] fails" \
  fails_cleanly "$work/o10.exr" "--validate-rate" "$ts" render --gbuffer "$sg" --lights "$sl" --out "$work/o10.exr" --validate-rate 2
check "render writes report, trace, debug EXR and PNG views, validation reports 0 errors" bash -c "
  '$ts' render --gbuffer '$sg' --lights '$sl' --out '$work/v.exr' --report '$work/v.html' --trace '$work/v.json' \
    --debug-exr '$work/vd.exr' --debug-png '$work/vpng' --validate-culling > '$work/v.log' &&
  grep -q ', 0 errors' '$work/v.log' && test -s '$work/v.html' && test -s '$work/v.json' && test -s '$work/vd.exr' &&
  test -s '$work/vpng/key.png'"
check "report compares two recorded frames" bash -c "
  '$ts' render --gbuffer '$sg' --lights '$sl' --out '$work/ra.exr' --record --stats '$work/ra.json' >/dev/null &&
  '$ts' report '$work/ra.json' '$work/ra.json' | grep -q 'key changed: 0 subtiles'"
check "report refuses stats without a recording, naming the file" bash -c "
  msg=\"\$('$ts' report '$work/r.json' '$work/ra.json' 2>&1)\"; rc=\$?
  [ \$rc -eq 1 ] && printf '%s' \"\$msg\" | grep -q 'r.json: no per-subtile recording'"

# Outputs whose directory is missing are refused before any work: the G-buffer named here does
# not exist, so an error about it would mean the scene was loaded (and the frame would follow).
check "render refuses a --stats in a missing directory before loading the scene, writing nothing" \
  fails_cleanly "$work/od.exr" "directory '$work/nodir' does not exist" "$ts" render --gbuffer "$work/absent.exr" --lights "$work/absent.json" --out "$work/od.exr" --stats "$work/nodir/s.json"
check "render refuses a --debug-png whose parent is missing before loading the scene" \
  fails_cleanly "$work/od.exr" "cannot create: directory '$work/nodir' does not exist" "$ts" render --gbuffer "$work/absent.exr" --lights "$work/absent.json" --out "$work/od.exr" --debug-png "$work/nodir/views"
check "watch refuses an --out in a missing directory at start-up (exit 1, not a run that cannot write)" bash -c "
  msg=\"\$(timeout 60 '$ts' watch --scene default --out '$work/nodir/f.exr' 2>&1)\"; rc=\$?
  [ \$rc -eq 1 ] && printf '%s' \"\$msg\" | grep -qF \"directory '$work/nodir' does not exist\""
check "bench refuses a --plot in a missing directory before measuring" \
  fails_cleanly "$work/nodir/p.svg" "directory '$work/nodir' does not exist" timeout 60 "$ts" bench --gbuffer "$work/absent.exr" --lights "$work/absent.json" --plot "$work/nodir/p.svg"

check "render writes --out into the --debug-png folder it creates, named with a trailing slash" bash -c "'$ts' export-scene --out '$work/pg' --width 64 --height 32 --num-lights 4 >/dev/null && '$ts' render --scene '$work/pg' --debug-png '$work/pg/views/' --out '$work/pg/views/frame.exr' >/dev/null && [ -f '$work/pg/views/frame.exr' ] && [ -f '$work/pg/views/key.png' ]"
check "render suggests the built-in scene for a misspelt --scene" \
  fails_cleanly "$work/ds.exr" "unknown scene 'defualt' (did you mean 'default'?)" "$ts" render --scene defualt --out "$work/ds.exr"
check "watch names a --source folder that does not exist" \
  fails_cleanly "$work/ws.exr" "$work/nosrc: no such folder" timeout 60 "$ts" watch --scene default --source "$work/nosrc" --out "$work/ws.exr"

echo "$((checks - failures)) passed, $failures failed"
[ $failures -eq 0 ]
