#!/usr/bin/env bash
# On a fresh machine: installs dependencies, builds tileshade, renders the built-in default scene.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" --target tileshade
mkdir -p "$root/out"
"$root/build/cli/tileshade" render --scene default --out "$root/out/default.exr" --stats "$root/out/default.stats.json" "$@"
echo "rendered: $root/out/default.exr (statistics: $root/out/default.stats.json)"
