#!/usr/bin/env bash
# Issue-style speed comparison, in one run: VTK 9.1's projected tetrahedra mapper (Debian's
# python3-vtk9, on llvmpipe under Xvfb) against dvrcompare's GL coherent projection and the software
# base on stent_bench.json's work. Needs: apt-get install python3-vtk9 xvfb xauth (not part of the
# build or the tests). Usage: scripts/vtk_side_by_side.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
xvfb-run -a -s "-screen 0 1024x768x24" /usr/bin/python3 bench/vtk/projected_tetrahedra.py data/ct_stent.nrrd 2 "${VTK_PNG:-/dev/null}"
"$build/bench/gl_bench" --benchmark_filter='GlCoherentProjectionEgl|SoftwareCoherentProjection' --benchmark_min_time=1
