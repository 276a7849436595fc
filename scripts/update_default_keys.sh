#!/usr/bin/env bash
# Regenerates permutations/default_scene_keys.txt, the key set embedded in the tileshade executable:
# the built-in default scene's profiled keys per specular mode, merged by
# `tileshade-build build --max-keys N` (default 3) into N supersets per mode, so that the kernels a
# default frame resolves to fit one worker's default overlay area on every ISA (avx2's blobs are
# about twice avx512's; hit rate: benchmarks/key_sets.sh, `bench --key-sets --isa avx2`).
#   usage: scripts/update_default_keys.sh [N]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tool="$root/build/build_tools/tileshade-build"
n="${1:-3}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$tool" build --profile default --spec both --max-keys "$n" --isa avx512 --out "$tmp/out" --cache "$tmp/cache" \
  -j 2 >"$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }
python3 - "$tmp/out/key_map.json" "$root/permutations/default_scene_keys.txt" "$n" <<'PY'
import json, sys
src, dest, n = sys.argv[1], sys.argv[2], sys.argv[3]
m = json.load(open(src))
out = ["# permutations/default_scene_keys.txt — the keys embedded in the tileshade executable: the",
       "# built-in default scene's (1280x720, 1024 lights, seed 1) profiled keys per specular mode, merged",
       f"# by `tileshade-build build --profile default --max-keys {n}` into {n} supersets per mode (its",
       "# key_map.json says which serves which), so that the kernels a default frame resolves to fit one",
       "# worker's default overlay area. Regenerate with scripts/update_default_keys.sh after classifier,",
       "# scene or feature-table changes; benchmarks/key_sets.sh measures the hit rate."]
for mode in m["modes"]:
    uses = {}
    for k in mode["keys"]:
        uses.setdefault((k["served_by"], k["served_by_features"]), 0)
        uses[(k["served_by"], k["served_by_features"])] += k["uses"]
    total = sum(k["uses"] for k in mode["keys"])
    built = sorted(((u, f) for (key, f), u in uses.items() if key != mode["uber"]), reverse=True)
    out.append(f"# {mode['mode']}: {mode['requested']} distinct keys in the frame ({total} subtiles) -> these "
               f"{len(built)}, serving {sum(u for u, _ in built)} subtiles (the übershader the rest)")
    out += [f for _, f in built]
open(dest, "w").write("\n".join(out) + "\n")
PY
echo "wrote $root/permutations/default_scene_keys.txt"
