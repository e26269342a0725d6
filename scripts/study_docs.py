#!/usr/bin/env python3
"""Writes docs/study.md from the study directories scripts/study_docs.sh made (argument: their parent).
Every figure on the page comes from a study.json; nothing is typed in by hand."""
import json
import os
import platform
import sys
import time

root = sys.argv[1]
SCENES = [("stent", "CT stent (`stent_bench.json`: 128 x 128 x 256 int16, 512 x 512, 93 % of cells transparent)"),
          ("mri", "MRI head from the top (`mri_head_top.json`: 181 x 217 x 181 uint8, 512 x 512, most cells visible)"),
          ("imide", "imide potential (`imide_raycast.json`: 23 x 43 x 48 float32, 256 x 256)")]
BUDGETS = [2.0, 1.0, 0.5, 0.1]  # RMSE on the 0-255 scale


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def fmt_s(v):
    return f"{v:.3f}" if v >= 0.01 else f"{v:.4f}"


def gl_renderer(study):
    for p in study["points"]:
        info = p.get("backend_info") or {}
        if p["backend"] == "gl" and info.get("renderer"):
            return info["renderer"]
    return None


def rgb255(error):
    """RMSE over r, g, b on the 0-255 scale, from the per-channel MSE the study records."""
    channels = error["per_channel"]["channels"]
    mse = sum(channels[c]["mse"] for c in ("r", "g", "b")) / 3
    return 255 * mse ** 0.5


def valid_peers(study):
    """Peers scored on their colour alone. A VTK image with its framebuffer alpha (written by an earlier
    vtk_render.py) was read as straight alpha and premultiplied again: its error says nothing."""
    return [p for p in study["peers"] if p["info"].get("image_conventions", {}).get("alpha") is False]


def rows(study):
    out = []
    for p in study["points"]:
        t = p["render_seconds"]
        out.append(dict(label=p["label"], kind=p["backend"], median=t["median"], lo=t["min"], hi=t["max"],
                        rmse255=p["error"]["rmse_255"], rgb255=rgb255(p["error"]), max_abs=p["error"]["max_abs"],
                        front=p["pareto"], layers=p.get("layers", [])))
    for p in valid_peers(study):
        t = p["render_seconds"]
        out.append(dict(label=p["name"], kind="other", median=t["median"], lo=t["min"], hi=t["max"],
                        rmse255=p["error"]["rmse_255"], rgb255=rgb255(p["error"]), max_abs=p["error"]["max_abs"],
                        front=p["pareto"], layers=[]))
    return out


print("# The speed/accuracy trade, measured\n")
print("This page is written by `scripts/study_docs.sh` from the studies of `examples/studies/`; do not edit it "
      "by hand. It is a practical evaluation in the manner of Meißner, Huang, Bartz, Mueller and Crawfis (VolVis "
      "2000): every algorithm of Table 1, on the software base and on the GL path, on fixed data with every "
      "algorithm-independent parameter (volume, transfer function, view, image size) held constant, against one "
      "reference, with VTK 9.1's two ray cast mappers on the same plots.\n")
print("## How it is measured\n")
print("- **Error**: the RMSE against the `reference` preset (adaptive RK4 in float64) over the premultiplied "
      "r, g, b and a (`rmse_rgba`) or, where the study file says `\"error_channels\": \"rgb\"`, over r, g, b "
      "(`rmse_rgb`, the colour over black), quoted here on the 0-255 scale (255 x the 0-1 figure). VTK's images "
      "are 8-bit framebuffers over black; their alpha is not the volume's opacity, so they are compared on r, g, b, "
      "and their error includes the 8-bit rounding (about 0.29/255 alone for a uniform rounding error).")
print("- **Table 1's interpolation**: the texture, shear-warp, projection and splatting presets classify the "
      "grid points before interpolating (colour interpolation), the reference and ray casting after (data "
      "interpolation); where the two orders differ, that modelling difference dominates their error and no step "
      "removes it (their orders read about 0). That is a finding about the algorithms, not about their sampling.")
print("- **The reference's own error** is estimated by rendering it again at a tenth of its tolerance; the study "
      "warns when it is not below a tenth of the smallest error measured.")
print("- **Time**: a warm-up render, then the median, minimum and maximum of the timed renders, render time only "
      "(the volume is read once; GL context creation is recorded apart). VTK is timed by its own harness "
      "(`scripts/vtk/vtk_render.py`) the same way: one warm-up frame, then the median of repeated `Render()` calls.")
print("- **The front**: a point is faster than another only when its slowest timed render is faster than the "
      "other's fastest; within that spread the smaller error wins. A point no other beats is on the front.")
print("- **Orders**: fitted by least squares on log(error) against log(step) over the asymptotic range; the "
      "expected order is 1 for a left Riemann sum in general and 2 when every ray enters and leaves through "
      "transparent space (the study tests the volume's surface and says which case the scene is in).\n")

first = None
for scene, _ in SCENES:
    path = os.path.join(root, scene, "study.json")
    if os.path.exists(path):
        first = json.load(open(path))
        break
print("## Conditions of this run\n")
load_file = os.path.join(root, "load_at_start.txt")
load = open(load_file).read().split() if os.path.exists(load_file) else [f"{os.getloadavg()[0]:.2f}"]
print(f"- Date: {time.strftime('%Y-%m-%d', time.gmtime())}; machine: {os.cpu_count()} cores, {cpu_model()}; "
      f"load average when the studies started: {' '.join(load)} (times on a loaded machine are slower and spread wider; "
      "the ratios within one run are what to compare).")
if first is not None:
    r = gl_renderer(first)
    if r:
        print(f"- GL: {r} (EGL surfaceless, Mesa).")
    vtk = [p for p in first["peers"]]
    if vtk:
        info = vtk[0]["info"]
        print(f"- VTK {info.get('vtk_version', '?')} under Xvfb on {info.get('renderer', '?')}.")
print()

for scene, title in SCENES:
    path = os.path.join(root, scene, "study.json")
    if not os.path.exists(path):
        continue
    s = json.load(open(path))
    print(f"## {title}\n")
    ref = s["reference"]
    print(f"Reference: tolerance {ref['tolerance']:g}, {ref['seconds']:.2f} s; rendered again at "
          f"{ref['check_tolerance']:g} it differs by RMSE {255 * ref['estimated_error']['rmse']:.2g}/255 "
          f"({'converged well below every point' if ref['converged'] else 'NOT converged below the points: ' + ref['note']}). "
          f"Rays {'enter and leave through transparent space' if s['boundary_transparent'] else 'do not all enter and leave through transparent space'}.\n")
    name = s["error"]["name"]
    print(f"The study's error is `{name}`; the table also gives the RMSE over r, g, b alone (the colour over "
          "black), from the same per-channel figures.")
    left_out = len(s["peers"]) - len(valid_peers(s))
    if left_out:
        print(f" This run's {left_out} VTK image(s) kept VTK's framebuffer alpha, which made the images read as "
              "straight alpha and premultiplied a second time; they are left out here, and so is this run's plot "
              "(which draws them). Run `scripts/study_docs.sh` again for VTK's rows on this scene.")
    print()
    if not left_out:
        print(f"![error against time, {scene}](images/study/{scene}_pareto.svg)\n")
    print(f"| point | backend | median s | min .. max s | {name}/255 | r, g, b RMSE/255 | max abs | front |")
    print("|---|---|---|---|---|---|---|---|")
    for r in sorted(rows(s), key=lambda r: r["median"]):
        print(f"| {r['label']} | {r['kind']} | {fmt_s(r['median'])} | {fmt_s(r['lo'])} .. {fmt_s(r['hi'])} | "
              f"{r['rmse255']:.3g} | {r['rgb255']:.3g} | {r['max_abs']:.3g} | {'yes' if r['front'] else ''} |")
    print()
    fits = [v for v in s["variants"] if v["order_fit"]]
    if fits:
        print("| variant | fitted order | points in range | expected | finding |")
        print("|---|---|---|---|---|")
        for v in fits:
            f = v["order_fit"]
            order = f"{f['order']:.2f}" if f["defined"] else "n/a"
            exp = f"{v['expected_order']:.0f}" if v["expected_order"] is not None else "n/a"
            print(f"| {v['name']} | {order} | {f['points_in_range']} | {exp} | {v['finding'] or f['note'] or ''} |")
        print()
    print(f"Which setting wins at which error budget (by `{name}`; the fastest point within it; points whose "
          "spread overlaps the winner's are as fast and named too):\n")
    print("| RMSE/255 budget | fastest within it | also as fast |")
    print("|---|---|---|")
    allr = rows(s)
    for b in BUDGETS:
        ok = [r for r in allr if r["rmse255"] <= b]
        if not ok:
            print(f"| {b:g} | none | |")
            continue
        w = min(ok, key=lambda r: r["median"])
        ties = [r["label"] for r in ok if r is not w and not (r["lo"] > w["hi"])]
        print(f"| {b:g} | {w['label']} ({fmt_s(w['median'])} s, {w['rmse255']:.3g}/255) | {', '.join(ties)} |")
    print()
    layered = [r for r in rows(s) if r["layers"]]
    if layered:
        name = layered[0]["layers"][0]["name"]
        print(f"Where the renderings went differently (threshold `a >= 0.3`, `{name}`: mean and max |difference| "
              "in cells against the reference, pixels that reach it on one side only):\n")
        print("| point | mean abs | max abs | only point / only reference |")
        print("|---|---|---|---|")
        for r in layered:
            l = r["layers"][0]
            mean = l["mean_abs_difference"]
            print(f"| {r['label']} | {mean if mean is None else f'{mean:.3g}'} | {l['max_abs_difference']:.3g} | "
                  f"{l['pixels_only_point']} / {l['pixels_only_reference']} |")
        print()

scale = os.path.join(root, "scale.txt")
if os.path.exists(scale):
    print("## Cost at scale\n")
    print("`build/bench/scale_bench 512`: the raycast preset on Marschner-Lobb volumes of N^3 grid points in one "
          "world box (step half a cell, so a ray takes about 2 samples a cell at every N), 512 x 512, then N = 128 "
          "at image sizes 128^2 to 4096^2; the best of up to two renders, peak resident memory of the process "
          "during the render. The fitted exponents are least squares on log-log axes.\n")
    print("```")
    print(open(scale).read().rstrip())
    print("```\n")
    load = os.path.join(root, "scale_load.txt")
    load_text = f" (load average {open(load).read().split()[0]} at its start)" if os.path.exists(load) else ""
    print(f"The figures come from the run above{load_text}. A cost linear in the fragments fits an exponent of 1 "
          "against them; the peak includes the volume. docs/speed.md (Scale) says what the base does to keep "
          "the memory independent of the volume and where the time goes.")
