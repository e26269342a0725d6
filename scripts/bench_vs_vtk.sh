#!/usr/bin/env bash
# The base against the renderers users would pick instead, in one run: for stent_bench, the MRI head
# seen from the top and the molecule, each setting's median render time, spread (max - min) and RMSE
# (0-255 scale) against the converged reference (`dvrcompare study --steps`), with VTK 9.1's
# fixed-point and GPU ray cast mappers beside them when python3-vtk9, xvfb and xauth are installed
# (scripts/vtk/vtk_peers.sh), and the ratio of target 1: the fastest software setting within
# 0.1/255 over VTK fixed-point's time (<= 1 is the target).
# Usage: scripts/bench_vs_vtk.sh [BUILD_DIR] [REPETITIONS]   (environment STEPS, default 1,0.5,0.25,0.125)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
repetitions=${2:-3}
steps=${STEPS:-1,0.5,0.25,0.125}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
have_vtk=0
if /usr/bin/python3 -c "import vtk" 2>/dev/null && command -v xvfb-run >/dev/null; then have_vtk=1; fi
echo "load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores; VTK: $([ $have_vtk = 1 ] && echo yes || echo 'not installed (python3-vtk9 xvfb xauth)')"
for spec in examples/specs/stent_bench.json examples/specs/mri_head_top.json examples/specs/imide_raycast.json; do
    name=$(basename "$spec" .json)
    peers=()
    if [ $have_vtk = 1 ]; then
        scripts/vtk/vtk_peers.sh "$spec" "$out/$name/vtk" "$repetitions" "$build" >/dev/null
        peers=(--peers "$out/$name/vtk/peers.json")
    fi
    "$build/apps/dvrcompare" study "$spec" --steps "$steps" --repetitions "$repetitions" \
        -o "$out/$name/study" "${peers[@]}" >/dev/null 2>&1
    /usr/bin/python3 - "$spec" "$out/$name/study/study.json" <<'PY'
import json, sys
spec, path = sys.argv[1], sys.argv[2]
d = json.load(open(path))
print(f"\n{spec}")
print(f"  {'renderer':44s} {'median s':>9s} {'spread s':>9s} {'RMSE/255':>9s}")
rows = []
for p in d["points"]:
    t = p["render_seconds"]
    rows.append((p["label"], t["median"], t["max"] - t["min"], p["error"]["rmse_255"], "software"))
for p in d.get("peers", []):
    t = p["render_seconds"]
    kind = "fixed_point" if "fixed-point" in p["name"] else "gpu" if "GPU" in p["name"] else "peer"
    rows.append((p["name"], t["median"], t["max"] - t["min"], p["error"]["rmse_255"], kind))
for label, median, spread, err, _ in rows:
    print(f"  {label:44s} {median:9.3f} {spread:9.3f} {err:9.3f}")
fixed = [r for r in rows if r[4] == "fixed_point"]
good = [r for r in rows if r[4] == "software" and r[3] <= 0.1]
if fixed and good:
    best = min(good, key=lambda r: r[1])
    print(f"  target 1: fastest setting within 0.1/255 ({best[0]}, {best[1]:.3f} s) / VTK fixed-point "
          f"({fixed[0][1]:.3f} s at {fixed[0][3]:.2f}/255) = {best[1] / fixed[0][1]:.2f} (target <= 1)")
elif not good:
    print("  target 1: no setting of these steps within 0.1/255")
else:
    print("  target 1: VTK not measured")
PY
done
