#!/usr/bin/env bash
# The main job on the bundled data: installs what is missing, builds, renders the CT volume with
# the base ray caster and with coherent projection, and compares the two.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh --target dvrcompare  # only what this job runs; scripts/test.sh builds the rest
./build/apps/dvrcompare render examples/paper/gallery_stent.json -o out/stent_raycast
./build/apps/dvrcompare compare examples/specs/stent_raycast_cellface.json examples/specs/stent_coherent_projection.json \
    -o out/stent_cellface_vs_coherent --magnify auto || [ $? -eq 1 ]  # exit 1: the images differ, as expected
echo "images: out/stent_raycast/image.png, report: out/stent_cellface_vs_coherent/report.html"
