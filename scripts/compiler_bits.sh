#!/usr/bin/env bash
# Renders a few specs (every software preset on the imide volume at 64 x 64, with a threshold
# metric, and the paper's Fig. 3 with quad polygons) with two dvrcompare binaries, e.g. the GCC
# build and the clang one, at different thread counts, and requires the same bits in image.exr and
# in every metric layer. Bit-exactness across compilers relies on -ffp-contract=off (CMakeLists.txt).
#   scripts/compiler_bits.sh DVRCOMPARE_A DVRCOMPARE_B
set -euo pipefail
cd "$(dirname "$0")/.."
a=$(realpath "$1")
b=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
specs="$PWD/examples/specs"
status=0
for name in imide_raycast imide_raycast_cellface imide_coherent_projection imide_shear_warp \
            imide_splatting imide_volume_texture imide_reference paper_fig3_quad; do
  cat >"$tmp/$name.json" <<JSON
{ "base": "$specs/$name.json", "view": { "width": 64, "height": 64 },
  "metrics": { "threshold": [ { "condition": "a >= 0.3" } ] } }
JSON
  "$a" render "$tmp/$name.json" -o "$tmp/$name.a" -j 2 >/dev/null
  "$b" render "$tmp/$name.json" -o "$tmp/$name.b" -j 1 >/dev/null
  files=0
  while IFS= read -r f; do
    files=$((files + 1))
    if ! cmp -s "$tmp/$name.a/$f" "$tmp/$name.b/$f"; then
      echo "compiler_bits: $name: $f differs between $1 and $2"
      status=1
    fi
  done < <(cd "$tmp/$name.a" && find . -name '*.exr' | sort)
  if [ "$files" -lt 2 ]; then
    echo "compiler_bits: $name: expected image.exr and a layer, found $files .exr files"
    status=1
  fi
done
if [ $status -eq 0 ]; then echo "compiler_bits: 8 specs, the same bits from $1 and $2"; fi
exit $status
