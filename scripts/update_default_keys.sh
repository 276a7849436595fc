#!/usr/bin/env bash
# Regenerates permutations/default_scene_keys.txt: the 24 most frequent subtile keys of the
# built-in default scene per specular mode (the key set embedded in the tileshade executable).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
ts="$root/build/cli/tileshade"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
for sp in exact sg; do
  "$ts" render --scene default --mode uber --spec "$sp" --out "$tmp/f.exr" --stats "$tmp/$sp.json" >/dev/null
done
python3 - "$tmp" "$root/permutations/default_scene_keys.txt" <<'PY'
import json, sys
tmp, dest = sys.argv[1], sys.argv[2]
out = ["# permutations/default_scene_keys.txt — the keys embedded in the tileshade executable: the 24",
       "# most frequent subtile keys of the built-in default scene (1280x720, 1024 lights, seed 1) per",
       "# specular mode, as the classifier reports them (`tileshade render --mode uber --spec MODE",
       "# --stats F`, field 'permutations'). Other keys resolve to the cheapest embedded superset or the",
       "# übershader. Regenerate with scripts/update_default_keys.sh after classifier or scene changes."]
for sp in ("exact", "sg"):
    ks = sorted(json.load(open(f"{tmp}/{sp}.json"))["permutations"], key=lambda k: -k["subtile_passes"])
    tot = sum(k["subtile_passes"] for k in ks)
    top = ks[:24]
    out.append(f"# {sp}: {len(ks)} distinct keys in the frame; these 24 cover "
               f"{sum(k['subtile_passes'] for k in top)} of {tot} subtiles")
    out += [k["features"] for k in top]
open(dest, "w").write("\n".join(out) + "\n")
PY
echo "wrote $root/permutations/default_scene_keys.txt"
