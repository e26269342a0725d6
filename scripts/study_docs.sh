#!/usr/bin/env bash
# Runs the speed/accuracy studies of examples/studies/ (every Table 1 algorithm on the software base and
# on GL, with VTK 9.1's fixed-point and GPU ray cast mappers as peers where python3-vtk9 and xvfb are
# installed) and writes docs/study.md and its plots (docs/images/study/) from the studies' study.json.
# The figures in docs/study.md are written here and nowhere else. Times depend on the machine and its
# load; the page states the conditions of the run that made it.
# Usage: scripts/study_docs.sh [BUILD_DIR]   (about an hour on 2 shared cores; needs the benchmarks built)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=out/study_docs
mkdir -p "$out" docs/images/study
cut -d' ' -f1-3 /proc/loadavg > "$out/load_at_start.txt"  # the conditions the page states
have_vtk=0
if /usr/bin/python3 -c "import vtk" 2>/dev/null && command -v xvfb-run >/dev/null; then have_vtk=1; fi
for scene in stent imide mri; do
  study=examples/studies/${scene}_tradeoff.json
  spec=$(/usr/bin/python3 -c "import json,os,sys; s=json.load(open('$study'))['scene']; print(os.path.normpath(os.path.join(os.path.dirname('$study'), s)))")
  peers=()
  if [ "$have_vtk" = 1 ]; then
    # VTK's renders are kept between runs of this script; remove out/study_docs to make them again.
    [ -f "$out/${scene}_vtk/peers.json" ] || scripts/vtk/vtk_peers.sh "$spec" "$out/${scene}_vtk" 5 "$build"
    peers=(--peers "$out/${scene}_vtk/peers.json")
  fi
  "$build/apps/dvrcompare" study "$study" "${peers[@]}" -o "$out/$scene" | tee "$out/$scene.txt"
  cp "$out/$scene/pareto.svg" "docs/images/study/${scene}_pareto.svg"
  for f in "$out/$scene"/order_*.svg; do cp "$f" "docs/images/study/${scene}_$(basename "$f")"; done
done
# Cost at scale: render time and peak memory against N^3 volumes and image sizes, with fitted exponents.
cut -d' ' -f1-3 /proc/loadavg > "$out/scale_load.txt"
"$build/bench/scale_bench" 512 > "$out/scale.txt"
python3 scripts/study_docs.py "$out" > docs/study.md
echo "wrote docs/study.md"
