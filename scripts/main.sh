#!/usr/bin/env bash
# The main job on the bundled data: installs what is missing, builds, renders the CT volume with
# the base ray caster and with coherent projection, and compares the two.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh --target dvrcompare  # only what this job runs; scripts/test.sh builds the rest
./build/apps/dvrcompare render examples/paper/gallery_stent.json -o out/stent_raycast
# Both with the threshold metric (cells, eye and volume distance to a >= 0.3) and a pixel probe where
# they differ most, so report.html explains the difference as well as measuring it.
./build/apps/dvrcompare compare examples/specs/stent_raycast_cellface_explained.json \
    examples/specs/stent_coherent_projection_explained.json \
    -o out/stent_cellface_vs_coherent --magnify auto || [ $? -eq 1 ]  # exit 1: the images differ, as expected
echo "images: out/stent_raycast/image.png, report: out/stent_cellface_vs_coherent/report.html"
