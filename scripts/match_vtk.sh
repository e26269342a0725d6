#!/usr/bin/env bash
# Which algorithm VTK 9.1's two ray cast mappers are, in the paper's vocabulary: renders the bundled CT
# with vtkFixedPointVolumeRayCastMapper and vtkOpenGLGPUVolumeRayCastMapper through the project's VTK
# harness (scripts/vtk/vtk_render.py: the same volume, transfer function, view and step, under Xvfb) and
# runs `dvrcompare match` on each image. The harness writes 8-bit RGB PNGs of VTK's framebuffer colour,
# premultiplied over black (its framebuffer alpha is what blending left, not the volume's opacity), so
# the images are matched with --background 0,0,0: every candidate composited over black, alpha left out.
# Needs: apt-get install python3-vtk9 xvfb xauth (neither the build nor the tests need them).
# Usage: scripts/match_vtk.sh [SPEC] [OUT_DIR] [BUILD_DIR]; docs/matching.md quotes its output.
set -euo pipefail
spec=${1:-examples/specs/stent_raycast.json}
out=${2:-out/match_vtk}
build=${3:-build}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
"$build/apps/dvrcompare" render "$spec" -o "$out/dvrcompare" > /dev/null
for mapper in fixed_point gpu; do
  xvfb-run -a -s "-screen 0 1024x768x24" /usr/bin/python3 "$here/vtk/vtk_render.py" \
    "$out/dvrcompare/spec.resolved.json" "$mapper" "$out/vtk_$mapper" --repetitions 1 > /dev/null
  echo "== VTK $mapper"
  "$build/apps/dvrcompare" match "$spec" "$out/vtk_$mapper.png" --background 0,0,0 -o "$out/match_$mapper"
done
