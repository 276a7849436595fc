#!/usr/bin/env python3
# scripts/sponza_materials.py — writes a `tileshade import-scene --materials` file for Sponza from its Mitsuba scene.
#
# Sponza's OBJ has no `usemtl`: its groups name shapes, and sponza.xml (Mitsuba 0.x, shipped with the
# data) maps each shape "<group>-lib_<k>" to an MTL material. This reads that table with Python's XML
# parser and prints {"groups": {group: material}, "materials": {"*": {...}}}. Shapes split into
# several materials (walls, doors) take their first (lib_0) material: the OBJ keeps them as one group.
# Sponza's MTL has Ks 0 everywhere, so "*" gives every material a dielectric f0 of 0.04.
# Usage: scripts/sponza_materials.py ../shared/data/scenes/sponza/sponza.xml > sponza_materials.json
import json
import sys
import xml.etree.ElementTree as ET


def main() -> int:
    if len(sys.argv) != 2:
        print("usage: sponza_materials.py sponza.xml", file=sys.stderr)
        return 2
    root = ET.parse(sys.argv[1]).getroot()
    groups = {}
    for shape in root.iter("shape"):
        sid = shape.get("id", "")
        ref = shape.find("ref[@name='bsdf']")
        if "-lib_" not in sid or ref is None:
            continue
        group = sid.rsplit("-lib_", 1)[0]
        groups.setdefault(group, ref.get("id"))
    json.dump({"groups": dict(sorted(groups.items())), "materials": {"*": {"specular": 0.04}}}, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
