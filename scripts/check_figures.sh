#!/usr/bin/env bash
# Checks that the figures the docs quote from runs are those of the current binary: runs
# scripts/paper_figures.sh, scripts/gallery.sh and scripts/convergence_figures.sh into a scratch
# directory and compares what they write with docs/paper_figures.md, docs/gallery.md (and their
# pictures) and docs/convergence.md. Times (the gallery's "0.26 s" and the
# machine line) are left out of the comparison: they are not deterministic. Any other difference fails,
# and the fix is to re-run the two scripts and commit what they write.
#
#   scripts/check_figures.sh [BUILD_DIR] [SCRATCH_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="$(cd "${1:-build}" && pwd)"
scratch="${2:-$build_dir/check_figures}"
rm -rf "$scratch"
mkdir -p "$scratch/paper_images" "$scratch/gallery_images"
PAPER_OUT="$scratch/paper_out" PAPER_IMAGES="$scratch/paper_images" PAPER_DOC="$scratch/paper_figures.md" \
  bash scripts/paper_figures.sh "$build_dir" >"$scratch/paper.log" 2>&1 || { cat "$scratch/paper.log"; exit 1; }
GALLERY_OUT="$scratch/gallery_out" GALLERY_IMAGES="$scratch/gallery_images" GALLERY_DOC="$scratch/gallery.md" \
  bash scripts/gallery.sh "$build_dir" >"$scratch/gallery.log" 2>&1 || { cat "$scratch/gallery.log"; exit 1; }

CONVERGENCE_DOC="$scratch/convergence.md" bash scripts/convergence_figures.sh "$build_dir" >"$scratch/convergence.log" 2>&1 ||
  { cat "$scratch/convergence.log"; exit 1; }

status=0
if ! diff docs/convergence.md "$scratch/convergence.md" >"$scratch/convergence.diff"; then
  echo "docs/convergence.md differs from what the current binary gives (re-run scripts/convergence_figures.sh):"
  head -20 "$scratch/convergence.diff"
  status=1
fi
# The pages, without their times: "<br>0.26 s" cells and the sentence naming the machine.
untimed() { sed -e 's/<br>[0-9.]* s |/ |/g' -e 's/ on [^;]*cores;/ on MACHINE;/' -e 's/ on [^;]*threads*;/ on MACHINE;/' "$1"; }
for page in paper_figures gallery; do
  # The scratch run names its own output directories where the committed page names out/.
  sed -i -e "s|$scratch/paper_out/|out/paper/|g" -e "s|$scratch/gallery_out/|out/gallery/|g" "$scratch/$page.md"
  if ! diff <(untimed "docs/$page.md") <(untimed "$scratch/$page.md") >"$scratch/$page.diff"; then
    echo "docs/$page.md differs from what the current binary gives (re-run scripts/${page%_figures}*.sh):"
    head -20 "$scratch/$page.diff"
    status=1
  fi
done
for pair in "docs/images/paper:$scratch/paper_images" "docs/images/gallery:$scratch/gallery_images"; do
  committed="${pair%%:*}"; fresh="${pair#*:}"
  for f in "$fresh"/*; do
    name="$(basename "$f")"
    # The thumbnails are oiiotool montages, whose files carry oiiotool's own metadata: their pixels
    # are compared (idiff, from openimageio-tools), not their bytes.
    case "$name" in
      *_thumb.png)
        if command -v idiff >/dev/null 2>&1 && ! idiff -q "$f" "$committed/$name" >/dev/null 2>&1; then
          echo "$committed/$name differs from what the current binary gives"
          status=1
        fi
        continue ;;
    esac
    if ! cmp -s "$f" "$committed/$name"; then
      echo "$committed/$name differs from what the current binary gives"
      status=1
    fi
  done
done
[ "$status" = 0 ] && echo "docs/paper_figures.md, docs/gallery.md, their pictures and docs/convergence.md match the current binary"
exit "$status"
