#!/usr/bin/env bash
# tests/parser_agreement_test.sh — tileshade and tileshade-build parse their shared commands with the
# one parser (command_line/arguments.h): the same refusal of "--out --help", the same range checks
# and the same help layout, word for word once the program name is taken out.
#   parser_agreement_test.sh TILESHADE TILESHADE_BUILD
set -u
ts="$1"; tsb="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# both NAME ARGS...: runs "tileshade ARGS" and "tileshade-build ARGS" from an empty directory (so a
# refused option writes nothing anywhere); records exit codes and both streams, program names removed.
both() {
  local name="$1"; shift
  (cd "$work" && "$ts" "$@" >"$name.ts.out" 2>"$name.ts.err"; echo $? >"$name.ts.rc")
  (cd "$work" && "$tsb" "$@" >"$name.tsb.out" 2>"$name.tsb.err"; echo $? >"$name.tsb.rc")
  for s in out err; do
    sed 's/tileshade-build/PROGRAM/g; s/tileshade/PROGRAM/g' "$work/$name.ts.$s" >"$work/$name.ts.$s.n"
    sed 's/tileshade-build/PROGRAM/g; s/tileshade/PROGRAM/g' "$work/$name.tsb.$s" >"$work/$name.tsb.$s.n"
  done
}
agree() {  # agree NAME RC PHRASE: both exited RC, printed the same, and PHRASE is in what they printed
  local name="$1" rc="$2" phrase="$3"
  [ "$(cat "$work/$name.ts.rc")" = "$rc" ] || fail "$name: tileshade exited $(cat "$work/$name.ts.rc"), expected $rc"
  [ "$(cat "$work/$name.tsb.rc")" = "$rc" ] || fail "$name: tileshade-build exited $(cat "$work/$name.tsb.rc"), expected $rc"
  for s in out err; do
    cmp -s "$work/$name.ts.$s.n" "$work/$name.tsb.$s.n" ||
      fail "$name: std$s differs: $(diff "$work/$name.ts.$s.n" "$work/$name.tsb.$s.n" | head -5)"
  done
  cat "$work/$name.ts.out" "$work/$name.ts.err" | grep -qF -- "$phrase" || fail "$name: output lacks '$phrase'"
}

both out_help build --out --help
agree out_help 1 "option --out needs a value"
[ -z "$(ls -A "$work" | grep -v '^out_help\.')" ] || fail "out_help: something was written: $(ls -A "$work")"

both jobs_zero build -j 0 --keys /nonexistent
agree jobs_zero 1 "--jobs"
both jobs_word build --jobs many --keys /nonexistent
agree jobs_word 1 "--jobs"
both unknown build --frobnicate
agree unknown 1 "--frobnicate"

for c in build build-one build-catalog; do
  both "help_$c" "$c" --help
  agree "help_$c" 0 "  -h, --help                  show this help"
  grep -q "^usage: tileshade $c" "$work/help_$c.ts.out" || fail "help_$c: tileshade's usage line"
  grep -q "^usage: tileshade-build $c" "$work/help_$c.tsb.out" || fail "help_$c: tileshade-build's usage line"
done

[ $failures -eq 0 ] && echo "tileshade and tileshade-build agree on --out --help, -j ranges, unknown options and help"
exit $((failures > 0))
