#!/usr/bin/env bash
# benchmarks/error_report.sh — the full speed-against-error report in one command: imports Sponza
# from ../shared/data/scenes/sponza (beside the clone, never copied in; skipped with a message when
# it or `unzip` is absent), then runs `tileshade error-report` on the default scene, the hard cases
# and Sponza. The figures of docs/error_report.md and the README chart come from this script.
#   usage: benchmarks/error_report.sh OUT_DIR [FRAMES] [WIDTH HEIGHT]   (default 7, 640 360)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exe="${TILESHADE:-$root/build/cli/tileshade}"
out="${1:?usage: benchmarks/error_report.sh OUT_DIR [FRAMES] [WIDTH HEIGHT]}"
frames="${2:-7}"; width="${3:-640}"; height="${4:-360}"
[ -x "$exe" ] || { echo "error_report.sh: $exe missing (scripts/build.sh --target tileshade)" >&2; exit 1; }
data="$root/../shared/data/scenes/sponza"
work="$(mktemp -d /tmp/tileshade-errorreport.XXXXXX)"
trap 'rm -rf "$work"' EXIT
scenes=()
if [ -f "$data/sponza_obj.zip" ] && command -v unzip >/dev/null; then
  unzip -q -o -d "$work/model" "$data/sponza_obj.zip"
  ln -sf "$data/sponza.mtl" "$data/textures" "$work/model/"
  "$root/scripts/sponza_materials.py" "$data/sponza.xml" > "$work/model/materials.json"
  "$exe" import-scene "$work/model/sponza.obj" --materials "$work/model/materials.json" --out "$work/sponza" \
    --path inside --width "$width" --height "$height" --lights 256 >&2
  scenes=(--scene "$work/sponza")
else
  echo "error_report.sh: Sponza skipped: $data/sponza_obj.zip or unzip is absent" >&2
fi
"$exe" error-report --out "$out" --frames "$frames" --width "$width" --height "$height" "${scenes[@]}"
