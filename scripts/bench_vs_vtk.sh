#!/usr/bin/env bash
# The base against the renderers users would pick instead, in one run: for stent_bench, the MRI head
# seen from the top and the molecule, each setting's median render time, spread (max - min) and RMSE
# (0-255 scale) against the converged reference (`dvrcompare study --steps`), with VTK 9.1's
# fixed-point and GPU ray cast mappers beside them when python3-vtk9, xvfb and xauth are installed
# (scripts/vtk/vtk_peers.sh), and the ratios of the two targets: the fastest software setting within
# 0.1/255 over VTK fixed-point's time (<= 1 is the target), and the fastest GL ray caster setting
# at or under VTK GPU's error over VTK GPU's time (<= 0.5 is the target). The GL ray caster runs at
# each of GL_STEPS with empty-space skipping off and on, under the midpoint rule, and with early termination at 1 - 1/255
# (VTK GPU's threshold; the image then stays within 1/255 per channel of the full composite).
# The GL steps default to 0.5, 0.6, 0.7 and 0.75: on the MRI head from the top the fastest setting
# within VTK GPU's error is one of the larger ones (docs/speed.md).
# Usage: scripts/bench_vs_vtk.sh [BUILD_DIR] [REPETITIONS]
#   (environment STEPS, default 1,0.5,0.25,0.2,0.125; GL_STEPS, default 0.5,0.6,0.7,0.75; SPECS, default the three)
# Beside the spec's own algorithm at STEPS, the same under sampling_origin midpoint (ray casting), also
# with opacity_correction_table (the samples' opacity correction from a table),
# and raycast_cellface with the pre-integration table (in double and in float, the float path also
# with early termination at 0.999 and 0.9999) and with the exact rule it stands in for (data
# interpolation).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
repetitions=${2:-3}
steps=${STEPS:-1,0.5,0.25,0.2,0.125}
gl_steps=${GL_STEPS:-0.5,0.6,0.7,0.75}
specs=${SPECS:-examples/specs/stent_bench.json examples/specs/mri_head_top.json examples/specs/imide_raycast.json}
have_gl=0
# (grep reads the whole schema: with -q it could stop early and fail the pipe under pipefail)
if "$build/apps/dvrcompare" schema spec 2>/dev/null | grep empty_space_skipping >/dev/null; then have_gl=1; fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
have_vtk=0
if /usr/bin/python3 -c "import vtk" 2>/dev/null && command -v xvfb-run >/dev/null; then have_vtk=1; fi
echo "load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores; VTK: $([ $have_vtk = 1 ] && echo yes || echo 'not installed (python3-vtk9 xvfb xauth)')"
for spec in $specs; do
    name=$(basename "$spec" .json)
    peers=()
    if [ $have_vtk = 1 ]; then
        scripts/vtk/vtk_peers.sh "$spec" "$out/$name/vtk" "$repetitions" "$build" >/dev/null
        peers=(--peers "$out/$name/vtk/peers.json")
    fi
    # The study file: the spec's own algorithm at STEPS on the software base, and the GL ray caster.
    mkdir -p "$out/$name"
    /usr/bin/python3 - "$spec" "$steps" "$gl_steps" "$repetitions" "$have_gl" > "$out/$name/study_file.json" <<'PY'
import json, os, sys
spec, steps, gl_steps, repetitions, have_gl = sys.argv[1:]
steps = [float(s) for s in steps.split(",")]
gl_steps = [float(s) for s in gl_steps.split(",")]
algorithm = json.load(open(spec)).get("algorithm", {})
preset = algorithm.pop("preset", "raycast")
algorithm.pop("step", None)
variants = [{"preset": preset, "grid": {"step": steps}}]
if algorithm: variants[0]["algorithm"] = algorithm
if preset == "raycast" and algorithm.get("sampling_origin", "entry") == "entry":
    # The midpoint rule beside the left sum, at the same steps.
    variants.append({"name": "raycast midpoint", "preset": preset,
                     "algorithm": dict(algorithm, sampling_origin="midpoint"), "grid": {"step": steps}})
    # The same with the samples' opacity correction from the table (the fast path).
    variants.append({"name": "raycast midpoint, opacity table", "preset": preset,
                     "algorithm": dict(algorithm, sampling_origin="midpoint", opacity_correction_table=True),
                     "grid": {"step": steps}})
if preset == "raycast" and algorithm.get("interpolation", "data") == "data":
    # One segment per cell: the pre-integration table, and the exact rule it stands in for.
    for rule in ("preintegrated_table", "preintegrated"):
        variants.append({"name": f"raycast_cellface {rule}", "preset": "raycast_cellface",
                         "algorithm": dict(algorithm, cell_face_rule=rule)})
    # The table's float path (preintegration_arithmetic float32).
    variants.append({"name": "raycast_cellface preintegrated_table float32", "preset": "raycast_cellface",
                     "algorithm": dict(algorithm, cell_face_rule="preintegrated_table",
                                       preintegration_arithmetic="float32")})
    # The same with early termination: each channel stays within 1 - t of the full composite.
    variants.append({"name": "raycast_cellface preintegrated_table float32, early termination", "preset": "raycast_cellface",
                     "algorithm": dict(algorithm, cell_face_rule="preintegrated_table",
                                       preintegration_arithmetic="float32"),
                     "grid": {"early_termination": [0.999, 0.9999]}})
if have_gl == "1" and preset == "raycast":
    variants.append({"name": "raycast gl", "preset": "raycast", "algorithm": dict(algorithm), "backend": "gl",
                     "grid": {"step": gl_steps, "empty_space_skipping": [False, True]}})
    variants.append({"name": "raycast gl, early termination 1 - 1/255", "preset": "raycast",
                     "algorithm": dict(algorithm, early_termination=1 - 1 / 255), "backend": "gl",
                     "grid": {"step": gl_steps}})
    variants.append({"name": "raycast gl midpoint", "preset": "raycast", "backend": "gl",
                     "algorithm": dict(algorithm, sampling_origin="midpoint"), "grid": {"step": gl_steps}})
print(json.dumps({"scene": os.path.abspath(spec), "reference": {"tolerance": 1e-6},
                  "repetitions": int(repetitions), "threads": 0, "variants": variants}, indent=2))
PY
    "$build/apps/dvrcompare" study "$out/$name/study_file.json" -o "$out/$name/study" "${peers[@]}" >/dev/null 2>&1
    /usr/bin/python3 - "$spec" "$out/$name/study/study.json" <<'PY'
import json, sys
spec, path = sys.argv[1], sys.argv[2]
d = json.load(open(path))
print(f"\n{spec}")
print(f"  {'renderer':44s} {'median s':>9s} {'spread s':>9s} {'RMSE/255':>9s}")
rows = []
for p in d["points"]:
    t = p["render_seconds"]
    kind = "gl" if "gl" in p["label"] else "software"
    rows.append((p["label"], t["median"], t["max"] - t["min"], p["error"]["rmse_255"], kind))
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
gpu = [r for r in rows if r[4] == "gpu"]
gl = [r for r in rows if r[4] == "gl"]
if gpu and gl:
    fair = [r for r in gl if r[3] <= gpu[0][3]]
    if fair:
        best = min(fair, key=lambda r: r[1])
        print(f"  target 2: fastest GL ray caster setting at or under VTK GPU's error ({best[0]}, {best[1]:.3f} s "
              f"at {best[3]:.2f}/255) / VTK GPU ({gpu[0][1]:.3f} s at {gpu[0][3]:.2f}/255) = "
              f"{best[1] / gpu[0][1]:.2f} (target <= 0.5)")
    else:
        print("  target 2: no GL setting at or under VTK GPU's error")
PY
done
