#!/usr/bin/env bash
# Renders a dvrcompare spec with VTK 9.1's fixed-point and GPU ray cast mappers (scripts/vtk/vtk_render.py,
# python3-vtk9 under Xvfb, llvmpipe) and writes a peers file for `dvrcompare study --peers`:
# OUT_DIR/peers.json with each mapper's median render time, spread and image. The same volume,
# transfer function, view and step as the spec (its spec.resolved.json, from a render by dvrcompare).
# Needs: apt-get install python3-vtk9 xvfb xauth (neither the build nor the tests need them).
# Usage: scripts/vtk/vtk_peers.sh SPEC OUT_DIR [REPETITIONS] [BUILD_DIR]
set -euo pipefail
spec=$1
out=$2
repetitions=${3:-5}
build=${4:-build}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
# The resolved spec: every default filled in, paths absolute.
"$build/apps/dvrcompare" render "$spec" -o "$out/dvrcompare" > /dev/null
entries=()
for mapper in fixed_point gpu; do
  xvfb-run -a -s "-screen 0 1024x768x24" /usr/bin/python3 "$here/vtk_render.py" \
    "$out/dvrcompare/spec.resolved.json" "$mapper" "$out/vtk_$mapper" --repetitions "$repetitions" > /dev/null
  entries+=("$out/vtk_$mapper.json")
done
/usr/bin/python3 - "$out/peers.json" "${entries[@]}" <<'PY'
import json, os, sys
out = sys.argv[1]
peers = []
for path in sys.argv[2:]:
    r = json.load(open(path))
    r["image"] = os.path.relpath(r["image"], os.path.dirname(os.path.abspath(out)))
    r["name"] = f'{r["name"]} ({r["renderer"].split(" (")[0]})'
    peers.append(r)
json.dump({"peers": peers}, open(out, "w"), indent=2)
for p in peers:
    print(f'{p["name"]}: median {p["seconds"]:.3f} s (min {p["seconds_min"]:.3f}, max {p["seconds_max"]:.3f})')
print(f"wrote {out}")
PY
