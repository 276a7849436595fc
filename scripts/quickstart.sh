#!/usr/bin/env bash
# On a fresh machine: installs dependencies, builds tileshade, renders the built-in default scene.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" --target tileshade
mkdir -p "$root/out"
"$root/build/cli/tileshade" render --scene default --out "$root/out/default.exr" --stats "$root/out/default.stats.json" \
  --preview "$root/out/default.png" "$@"
echo "rendered: $root/out/default.exr (preview: $root/out/default.png, statistics: $root/out/default.stats.json)"
