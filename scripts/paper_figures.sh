#!/usr/bin/env bash
# Kim & Pang's Figs. 3-6 reproduced on the bundled data: renders, compares and probes the specs in
# examples/paper/, copies the pictures dvrcompare makes to docs/images/paper/ and writes
# docs/paper_figures.md with the pictures, the numbers (MSE/RMSE per channel, layer statistics,
# pixel probes) and what each figure shows.
#
#   scripts/paper_figures.sh [BUILD_DIR]
#
# BUILD_DIR (default: build) holds apps/dvrcompare. The render, compare and probe directories go to
# PAPER_OUT (default out/paper); their report.html files hold everything the pages leave out.
# oiiotool (openimageio-tools, installed with the other dependencies) makes the 256 x 256 thumbnails
# and reads single pixels of the metric layers; without it those are skipped.
# Environment: DVR_THREADS (default 0: all cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

build_dir="build"
for arg in "$@"; do
  case "$arg" in
    -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) build_dir="$arg" ;;
  esac
done
dvr="$build_dir/apps/dvrcompare"
if [ ! -x "$dvr" ]; then
  echo "paper_figures.sh: $dvr not found; build it first:" >&2
  echo "  cmake -S . -B $build_dir -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build $build_dir --target dvrcompare -j2" >&2
  exit 2
fi
out="${PAPER_OUT:-out/paper}"
threads="${DVR_THREADS:-0}"
images="${PAPER_IMAGES:-docs/images/paper}"
doc="${PAPER_DOC:-docs/paper_figures.md}"
specs="examples/paper"
have_oiiotool=0
command -v oiiotool >/dev/null 2>&1 && have_oiiotool=1

# The pixel of Fig. 6, chosen on the renderings: a pixel over the left lateral ventricle, where the
# low-opacity transfer function reaches a >= 0.31 inside the ventricle (about 85 mm deep) and the
# high-opacity one in the cortex (about 20 mm deep).
fig6_pixel=(98 134)

# ---- helpers ------------------------------------------------------------------------------------

# One value of a JSON file that dvrcompare wrote: KEY is a dotted path (tools/json_flat.awk).
json_get() {
  awk -f tools/json_flat.awk "$1" | awk -v k="$2" '!found && index($0, k "=") == 1 { print substr($0, length(k) + 2); found = 1 }'
}
# The index of the layer NAME in a report.json's "layers" list.
layer_index() {
  awk -f tools/json_flat.awk "$1" | awk -v n="$2" -F= '!found && $1 ~ /^layers\.[0-9]+\.name$/ && $2 == n { split($1, p, "."); print p[2]; found = 1 }'
}
num() { LC_ALL=C printf "%.${2:-2}f" "$1"; }
# A colormapped PNG that dvrcompare compare embedded in report.html, by the start of its alt text
# (the report draws each metric layer of both sides, and their difference, as PNGs).
extract_report_png() {
  local html="$1" alt="$2" target="$3"
  grep -o "alt=\"$alt\" src=\"data:image/png;base64,[^\"]*\"" "$html" | awk 'NR == 1' |
    sed 's/.*base64,//; s/"$//' | base64 -d >"$target.tmp"
  if [ ! -s "$target.tmp" ]; then
    rm -f "$target.tmp"
    echo "paper_figures.sh: no picture \"$alt\" in $html" >&2
    exit 1
  fi
  mv "$target.tmp" "$target"
}
# The value of pixel (X, Y) of a one-channel EXR layer ("nan" where it is not defined).
layer_value() {
  if [ "$have_oiiotool" = 1 ]; then
    oiiotool --dumpdata "$1" | awk -v p="Pixel ($2, $3):" '!found && index($0, p) { print $NF; found = 1 }'
  else
    echo "n/a"
  fi
}
# A 2 x 2 mosaic of four pictures, each fitted into 127 x 127, 2 pixels apart: 256 x 256.
thumbnail() {
  local target="$1"
  shift
  [ "$have_oiiotool" = 1 ] || return 0
  local args=()
  for f in "$@"; do args+=("$f" --fit:filter=lanczos3 127x127 --ch R,G,B); done
  oiiotool "${args[@]}" --mosaic:pad=2 2x2 -o "$target"
}
# Summary of a pixel probe's CSV for one channel CH (0 r, 1 g, 2 b, 3 a), depths measured from the
# volume entry T_ENTRY. The "feature" is the run of cells from the first to the last one whose
# absolute contribution is at least half the largest. Fields, separated by |:
#   1 contributing cells   2 cell of the largest absolute contribution   3 its depth   4 its value
#   5 its additive contribution   6 alpha accumulated in front of it   7 depth of the feature's first
#   cell   8 alpha accumulated in front of the feature   9 additive contributions within the feature
#   10 cell of the largest additive contribution   11 its depth   12 its value   13 sum of additive
probe_summary() {
  awk -F, -v te="$2" -v ch="$3" '
    FNR == 1 { next }
    NR == FNR { if ($(10 + ch) > max_abs) max_abs = $(10 + ch); next }
    {
      absolute = $(10 + ch); additive = $(14 + ch); ++n
      if (absolute == max_abs && cell_abs == "") {
        cell_abs = "(" $4 ", " $5 ", " $6 ")"; depth_abs = $7 - te; add_abs = additive; before_abs = acc
      }
      if (absolute >= max_abs / 2) {
        if (entry == "") { entry = $7 - te; before_entry = acc }
        feature += pending + additive; pending = 0
      } else if (entry != "") pending += additive
      if (n == 1 || additive > max_add) { max_add = additive; cell_add = "(" $4 ", " $5 ", " $6 ")"; depth_add = $7 - te }
      acc += $17; sum += additive
    }
    END {
      printf "%d|%s|%.1f|%.4f|%.4f|%.4f|%.1f|%.4f|%.4f|%s|%.1f|%.4f|%.4f\n", n, cell_abs, depth_abs, max_abs,
        add_abs, before_abs, entry, before_entry, feature, cell_add, depth_add, max_add, sum
    }' "$1" "$1"
}
# Image metrics of a report.json as a Markdown table: MSE and RMSE per channel on the 0-255 scale.
metrics_table() {
  local report="$1"
  echo "| channel | MSE (0-255) | RMSE (0-255) | max \|A &minus; B\| (0-1) | PSNR (dB) |"
  echo "|---|---|---|---|---|"
  for c in r g b a; do
    echo "| $c | $(num "$(json_get "$report" "image_metrics.channels.$c.mse_255")" 3) | $(num "$(json_get "$report" "image_metrics.channels.$c.rmse_255")" 3) | $(num "$(json_get "$report" "image_metrics.channels.$c.max_abs_difference")" 3) | $(num "$(json_get "$report" "image_metrics.channels.$c.psnr_db")" 1) |"
  done
}
run() {
  echo "+ dvrcompare $*" >&2
  local rc=0
  "$dvr" "$@" -j "$threads" >"$out/last_command.txt" 2>&1 || rc=$?
  # compare exits 1 when the images differ: that is a result here, not an error.
  if [ "$rc" -ne 0 ] && { [ "$1" != compare ] || [ "$rc" -ne 1 ]; }; then
    cat "$out/last_command.txt" >&2
    exit "$rc"
  fi
}

mkdir -p "$out" "$images"
rm -f "$images"/fig[3-6]_*.png "$images"/fig[3-6]_*.svg

# ---- Fig. 3: ray casting against projection with three polygonalizations --------------------------
fig3=(raycast quad tri_diag_02 tri_diag_13)
for p in "${fig3[@]}"; do
  run render "$specs/fig3_$p.json" -o "$out/fig3_$p"
  cp "$out/fig3_$p/image.png" "$images/fig3_$p.png"
done
for p in quad tri_diag_02 tri_diag_13; do
  run compare "$out/fig3_raycast" "$out/fig3_$p" -o "$out/fig3_raycast_vs_$p"
  cp "$out/fig3_raycast_vs_$p/difference.png" "$images/fig3_${p}_difference.png"
done
thumbnail "$images/fig3_thumb.png" "$images"/fig3_{raycast,quad,tri_diag_02,tri_diag_13}.png

# ---- Fig. 4: ray casting with cell-face sampling against polygon projection -----------------------
run compare "$specs/fig4_raycast_cellface.json" "$specs/fig4_coherent_projection.json" -o "$out/fig4"
cp "$out/fig4/a/image.png" "$images/fig4_raycast_cellface.png"
cp "$out/fig4/b/image.png" "$images/fig4_coherent_projection.png"
cp "$out/fig4/difference.png" "$images/fig4_difference_x10.png"
cp "$out/fig4/difference_signed.png" "$images/fig4_difference_signed_x10.png"
thumbnail "$images/fig4_thumb.png" "$images"/fig4_{raycast_cellface,coherent_projection,difference_x10,difference_signed_x10}.png

# ---- Fig. 5: number of cells to a threshold, its difference, pixel probes -------------------------
run compare "$specs/fig5_raycast_cellface.json" "$specs/fig5_coherent_projection.json" -o "$out/fig5"
extract_report_png "$out/fig5/report.html" 'A: [^"]*: threshold0_cells' "$images/fig5_cells_raycast_cellface_a011.png"
extract_report_png "$out/fig5/report.html" 'B: [^"]*: threshold0_cells' "$images/fig5_cells_coherent_projection_a020.png"
extract_report_png "$out/fig5/report.html" 'A [^ ]* B: threshold1_cells' "$images/fig5_cells_difference_a015.png"
# The probed pixel: where Fig. 4's images differ most in red.
fig5_pixel=("$(json_get "$out/fig4/report.json" image_metrics.channels.r.max_location.0)"
  "$(json_get "$out/fig4/report.json" image_metrics.channels.r.max_location.1)")
for p in raycast_cellface coherent_projection; do
  run probe "$specs/fig4_$p.json" --pixel "${fig5_pixel[0]},${fig5_pixel[1]}" -o "$out/fig5_probe_$p"
  for kind in absolute additive; do
    cp "$out/fig5_probe_$p/probe_${kind}_cells.svg" "$images/fig5_probe_${p}_$kind.svg"
  done
done
thumbnail "$images/fig5_thumb.png" "$images"/fig5_cells_{raycast_cellface_a011,coherent_projection_a020,difference_a015}.png \
  "$out/fig5_probe_raycast_cellface/probe_additive_cells.png"

# ---- Fig. 6: two transfer functions on the head, volume distance at 0.31, pixel probes ------------
run compare "$specs/fig6_tf_low.json" "$specs/fig6_tf_high.json" -o "$out/fig6"
cp "$out/fig6/a/image.png" "$images/fig6_tf_low.png"
cp "$out/fig6/b/image.png" "$images/fig6_tf_high.png"
extract_report_png "$out/fig6/report.html" 'A: [^"]*: threshold0_volume_distance' "$images/fig6_volume_distance_tf_low.png"
extract_report_png "$out/fig6/report.html" 'B: [^"]*: threshold0_volume_distance' "$images/fig6_volume_distance_tf_high.png"
for tf in low high; do
  run probe "$specs/fig6_tf_$tf.json" --pixel "${fig6_pixel[0]},${fig6_pixel[1]}" -o "$out/fig6_probe_$tf"
  for kind in absolute additive; do
    cp "$out/fig6_probe_$tf/probe_${kind}_cells.svg" "$images/fig6_probe_tf_${tf}_$kind.svg"
  done
done
thumbnail "$images/fig6_thumb.png" "$images"/fig6_tf_low.png "$images"/fig6_volume_distance_tf_low.png \
  "$images"/fig6_tf_high.png "$images"/fig6_volume_distance_tf_high.png

# ---- numbers for the page -------------------------------------------------------------------------
r4="$out/fig4/report.json"
r5="$out/fig5/report.json"
r6="$out/fig6/report.json"

# Fig. 5: shared range of the two cell-count maps, and the difference at 0.15.
i0="$(layer_index "$r5" threshold0_cells)"
i1="$(layer_index "$r5" threshold1_cells)"
cells_lo="$(awk -v a="$(json_get "$r5" "layers.$i0.a.minimum")" -v b="$(json_get "$r5" "layers.$i0.b.minimum")" 'BEGIN { print (a < b ? a : b) }')"
cells_hi="$(awk -v a="$(json_get "$r5" "layers.$i0.a.maximum")" -v b="$(json_get "$r5" "layers.$i0.b.maximum")" 'BEGIN { print (a > b ? a : b) }')"
d_min="$(json_get "$r5" "layers.$i1.difference.statistics.minimum")"
d_max="$(json_get "$r5" "layers.$i1.difference.statistics.maximum")"
d_range="$(awk -v a="$d_min" -v b="$d_max" 'BEGIN { a = a < 0 ? -a : a; b = b < 0 ? -b : b; print (a > b ? a : b) }')"
d_both="$(json_get "$r5" "layers.$i1.difference.count_both")"
d_split="n/a|n/a|n/a"
if [ "$have_oiiotool" = 1 ]; then
  d_split="$(oiiotool --dumpdata "$out/fig5/layers/threshold1_cells.difference.exr" |
    awk '/Pixel/ { v = $NF; if (v == "nan") next; if (v == 0) ++z; else if (v == 1 || v == -1) ++o; else ++m }
         END { printf "%d|%d|%d\n", z, o, m }')"
fi
IFS='|' read -r d_zero d_one d_more <<<"$d_split"

IFS='|' read -r p5r_n p5r_cabs p5r_dabs p5r_vabs p5r_addabs p5r_beforeabs p5r_entry p5r_beforeentry p5r_feature p5r_cadd p5r_dadd p5r_vadd p5r_sum <<<"$(
  probe_summary "$out/fig5_probe_raycast_cellface/probe.csv" "$(json_get "$out/fig5_probe_raycast_cellface/probe.json" pixel_probe.t_entry)" 0)"
IFS='|' read -r p5p_n p5p_cabs p5p_dabs p5p_vabs p5p_addabs p5p_beforeabs p5p_entry p5p_beforeentry p5p_feature p5p_cadd p5p_dadd p5p_vadd p5p_sum <<<"$(
  probe_summary "$out/fig5_probe_coherent_projection/probe.csv" "$(json_get "$out/fig5_probe_coherent_projection/probe.json" pixel_probe.t_entry)" 0)"

# Fig. 6: volume distance at the pixel, and the probes in alpha.
vd_low="$(layer_value "$out/fig6/a/layers/threshold0_volume_distance.exr" "${fig6_pixel[@]}")"
vd_high="$(layer_value "$out/fig6/b/layers/threshold0_volume_distance.exr" "${fig6_pixel[@]}")"
i6="$(layer_index "$r6" threshold0_volume_distance)"
vd_lo="$(awk -v a="$(json_get "$r6" "layers.$i6.a.minimum")" -v b="$(json_get "$r6" "layers.$i6.b.minimum")" 'BEGIN { print (a < b ? a : b) }')"
vd_hi="$(awk -v a="$(json_get "$r6" "layers.$i6.a.maximum")" -v b="$(json_get "$r6" "layers.$i6.b.maximum")" 'BEGIN { print (a > b ? a : b) }')"
vd_count_low="$(json_get "$r6" "layers.$i6.a.count")"
vd_count_high="$(json_get "$r6" "layers.$i6.b.count")"
IFS='|' read -r p6l_n p6l_cabs p6l_dabs p6l_vabs p6l_addabs p6l_beforeabs p6l_entry p6l_beforeentry p6l_feature p6l_cadd p6l_dadd p6l_vadd p6l_sum <<<"$(
  probe_summary "$out/fig6_probe_low/probe.csv" "$(json_get "$out/fig6_probe_low/probe.json" pixel_probe.t_entry)" 3)"
IFS='|' read -r p6h_n p6h_cabs p6h_dabs p6h_vabs p6h_addabs p6h_beforeabs p6h_entry p6h_beforeentry p6h_feature p6h_cadd p6h_dadd p6h_vadd p6h_sum <<<"$(
  probe_summary "$out/fig6_probe_high/probe.csv" "$(json_get "$out/fig6_probe_high/probe.json" pixel_probe.t_entry)" 3)"

rmse3() { # the RMSE (0-255) of r, g, b of a report, as "r / g / b"
  echo "$(num "$(json_get "$1" image_metrics.channels.r.rmse_255)") / $(num "$(json_get "$1" image_metrics.channels.g.rmse_255)") / $(num "$(json_get "$1" image_metrics.channels.b.rmse_255)")"
}

# ---- the page -------------------------------------------------------------------------------------
tmp="$doc.tmp.$$"
trap 'rm -f "$tmp"' EXIT
{
cat <<EOF
# The paper's figures on the bundled data

Kim & Pang's examples (Figs. 3 to 6 of "A Methodology for Comparing Direct Volume Rendering
Algorithms Using a Projection-Based Data Level Approach") reproduced with \`dvrcompare\` on the
volumes in \`data/\`. The molecule \`data/imide_potential.nrrd\` stands in for the paper's 64^3 Hipip,
and the Colin27 T1 MRI \`data/mri_head_ch2.nii.gz\` for its CT head, so the pictures and numbers are
not the paper's; what each figure shows is. Every picture is one that \`dvrcompare\` writes (the
colormapped metric layers are the PNGs embedded in the comparison report; only the 2 x 2
thumbnails \`images/paper/fig*_thumb.png\` are put together with \`oiiotool\`); the specs are in
\`examples/paper/\`, the full render, comparison and probe directories (with \`report.html\`) in
\`$out/\`. Regenerate everything with:

\`\`\`sh
scripts/paper_figures.sh [BUILD_DIR]
\`\`\`

Colour scales: metric layers use viridis (dark purple low, yellow high) with black where the metric
is not defined (the threshold is not reached); differences use blue (negative), white (0), red
(positive), symmetric about 0. Images are premultiplied RGBA over black.

## Fig. 3: polygonalization changes Gouraud shading

| ray casting | projection, \`quad\` | projection, \`tri_diag_02\` | projection, \`tri_diag_13\` |
|---|---|---|---|
| ![ray casting](images/paper/fig3_raycast.png) | ![quad](images/paper/fig3_quad.png) | ![tri_diag_02](images/paper/fig3_tri_diag_02.png) | ![tri_diag_13](images/paper/fig3_tri_diag_13.png) |
| \|ray casting &minus; projection\| &times; 10: | ![quad difference](images/paper/fig3_quad_difference.png) | ![tri_diag_02 difference](images/paper/fig3_tri_diag_02_difference.png) | ![tri_diag_13 difference](images/paper/fig3_tri_diag_13_difference.png) |
| RMSE against ray casting (0-255, r / g / b): | $(rmse3 "$out/fig3_raycast_vs_quad/report.json") | $(rmse3 "$out/fig3_raycast_vs_tri_diag_02/report.json") | $(rmse3 "$out/fig3_raycast_vs_tri_diag_13/report.json") |

The \`corners\` generator's 4^3 volume: 0 everywhere (translucent blue, opacity 0.15 per cell) except
grid points (0, 0, 0) and (3, 3, 0), value 1 (yellow, opacity 0.95), two corners of the front face's
diagonal, seen orthogonally to that face (\`examples/paper/fig3_*.json\`, 128 x 128; the base specs are
\`examples/specs/paper_fig3_*.json\`). All four use colour interpolation. Seen face-on, each cell
projects to one square, so the only differences are the scan conversion and the polygonalization
policy. Ray casting (volume scan conversion) interpolates the classified colours trilinearly at every
sample, so each corner's yellow fades bilinearly across its cell. The projection computes colours
only at the square's four vertices and Gouraud-shades in between. As one \`quad\` (scanline by
scanline, which is bilinear for an axis-aligned square) it keeps the ray caster's pattern; its
difference (second row) is a smooth blob over the corner cells, from integrating each cell once per
vertex instead of along every ray. Split into two triangles, the shading depends on the diagonal:
\`tri_diag_02\` cuts the corner cells along the diagonal that does not touch the yellow corner, so the
yellow fills a triangle with a sharp edge; \`tri_diag_13\` cuts along the diagonal through it, so the
yellow runs along the diagonal into the neighbouring triangle. The blue RMSE, about the same for all
three, is the translucent background's per-vertex integration; red and green carry the yellow
corners, where the three polygonalizations differ. The paper's point: the polygonalization
policy must be part of the specification.

## Fig. 4: ray casting with cell-face sampling against polygon projection

| (a) ray casting, cell-face sampling | (b) polygon projection (coherent projection) | (c) \|(a) &minus; (b)\| &times; 10 |
|---|---|---|
| ![ray casting, cell faces](images/paper/fig4_raycast_cellface.png) | ![coherent projection](images/paper/fig4_coherent_projection.png) | ![difference x10](images/paper/fig4_difference_x10.png) |

$(metrics_table "$r4")

(a) is the \`raycast_cellface\` preset (data interpolation: data reconstructed and classified at the
cell faces, \`average_data\`), (b) the \`coherent_projection\` preset (colour interpolation, polygon scan
conversion, colours at the projected polygons' vertices), both 256 x 256 on the same molecule, transfer
function and view (\`examples/specs/imide.json\`). (c) magnifies the absolute difference ten times, as
the paper does. The MSE and RMSE are per channel on the 0-255 scale (the paper's Fig. 4 lists
(4.88, 1.57, 2.98) and (2.21, 1.25, 1.73) for Hipip). Image level comparison ends here: it says where
the images differ (the rims of the atoms and of the blue lobes, and where red lies behind blue) and by
how much, not why.

## Fig. 5: what the rendering did, per pixel

| (a) number of cells to a >= 0.11, ray casting (cell faces) | (b) number of cells to a >= 0.2, projection | (c) (a) &minus; (b) in the number of cells to a >= 0.15 |
|---|---|---|
| ![cells to 0.11](images/paper/fig5_cells_raycast_cellface_a011.png) | ![cells to 0.2](images/paper/fig5_cells_coherent_projection_a020.png) | ![difference of cells to 0.15](images/paper/fig5_cells_difference_a015.png) |
| viridis from $(num "$cells_lo" 0) to $(num "$cells_hi" 0) cells (shared by (a) and (b)); black: not reached | | blue &minus;$(num "$d_range" 0), white 0, red +$(num "$d_range" 0) |

| pixel (${fig5_pixel[0]}, ${fig5_pixel[1]}) | (d) absolute contributions (alpha) | (e) additive contributions (alpha) |
|---|---|---|
| ray casting, cell faces | ![absolute, ray casting](images/paper/fig5_probe_raycast_cellface_absolute.svg) | ![additive, ray casting](images/paper/fig5_probe_raycast_cellface_additive.svg) |
| projection | ![absolute, projection](images/paper/fig5_probe_coherent_projection_absolute.svg) | ![additive, projection](images/paper/fig5_probe_coherent_projection_additive.svg) |

The same two renderings as Fig. 4, with threshold metrics (\`examples/paper/fig5_*.json\`): the
threshold layers of \`dvrcompare compare\` (\`threshold0_cells\`: 0.11 for ray casting, 0.2 for the
projection, the paper's text; its caption says 0.21) and the difference of \`threshold1_cells\`, a >= 0.15 on
both sides. The number of cells in (a) and (b) is first of all the depth of the first structure
behind the volume entry: the atoms nearest the entry (top) take the fewest cells, the ring of atoms
about 13; the blue lobes (opacity 0.6 per grid spacing at their core) are reached quickly at their
core and slowly at their rims, where the rays only graze them and opacity builds up over many cells
(green to yellow). On average (a) needs $(num "$(json_get "$r5" "layers.$i0.a.average")" 2) cells and (b), with its higher threshold,
$(num "$(json_get "$r5" "layers.$i0.b.average")" 2). In
(c), of the $d_both pixels where both reach 0.15, $d_zero need the same number of cells, $d_one differ by
one cell and $d_more by more (average $(num "$(json_get "$r5" "layers.$i1.difference.statistics.average")"), standard deviation
$(num "$(json_get "$r5" "layers.$i1.difference.statistics.standard_deviation")"), from $(num "$d_min" 0) to +$(num "$d_max" 0));
$(json_get "$r5" "layers.$i1.difference.count_only_b") pixels reach it only in the projection and $(json_get "$r5" "layers.$i1.difference.count_only_a") only in ray casting, along the silhouettes. The
differences lie at the boundaries between red and blue and on the outer rims, as in the paper, where the
projection's per-vertex colours, interpolated linearly across each polygon, build opacity at a different
rate than the ray caster's per-pixel cell-face samples. (The difference map's colours span its
extremes, &plusmn;$(num "$d_range" 0), so the common one-cell differences are pale.)

(d) and (e) probe the pixel where Fig. 4's images differ most in red, (${fig5_pixel[0]}, ${fig5_pixel[1]}), with both
algorithms: the cells the pixel's ray crosses, seen from the side (the arrow is the viewing
direction), coloured by their contribution to the pixel's alpha (the probe pictures draw alpha;
\`probe.csv\` in \`$out/fig5_probe_*/\` lists r, g, b and a per cell). The ray crosses the edge of a blue
lobe and then a red atom. In red, ray casting's largest absolute contribution is $(num "$p5r_vabs" 3) in cell
$p5r_cabs, $(num "$p5r_dabs" 1) units behind the volume entry, and the cells of the atom (those with at least half
of it) add $(num "$p5r_feature" 3) of red to the pixel behind $(num "$p5r_beforeentry" 3) of alpha accumulated in front of
them; in the projection the same cell contributes $(num "$p5p_vabs" 3), and the atom adds
$(num "$p5p_feature" 3) behind $(num "$p5p_beforeentry" 3): the per-vertex colours spread the lobe's opacity into cells
that the ray caster's cell-face samples find transparent here, and the atom's peaked potential, classified
at the vertices and then interpolated, gives less red than the data interpolated to the cell faces and
then classified. The pixel's red is $(num "$p5r_sum" 3) against $(num "$p5p_sum" 3), which is Fig. 4's largest red difference.
As in the paper, the absolute contributions stand out in a small region (the atom), while the additive
ones are damped by what lies in front of it.

## Fig. 6: two transfer functions on the head

| | (a) rendering | (b) volume distance to a >= 0.31 | (c) absolute contributions (alpha), pixel (${fig6_pixel[0]}, ${fig6_pixel[1]}) | (d) additive contributions (alpha) |
|---|---|---|---|---|
| low brain opacity | ![TF low](images/paper/fig6_tf_low.png) | ![volume distance, TF low](images/paper/fig6_volume_distance_tf_low.png) | ![absolute, TF low](images/paper/fig6_probe_tf_low_absolute.svg) | ![additive, TF low](images/paper/fig6_probe_tf_low_additive.svg) |
| high brain opacity | ![TF high](images/paper/fig6_tf_high.png) | ![volume distance, TF high](images/paper/fig6_volume_distance_tf_high.png) | ![absolute, TF high](images/paper/fig6_probe_tf_high_absolute.svg) | ![additive, TF high](images/paper/fig6_probe_tf_high_additive.svg) |

The paper's hypothetical case study, with the lateral ventricles as the feature to find (there is no
tumour in the template head; the ventricles are a compact structure, about 85 mm inside the head on a
lateral ray). Both rows are \`raycast\` (regular sampling every 0.25 mm, data interpolation) from the left
(\`examples/paper/fig6_*.json\`); the transfer functions differ in one value only, the opacity of grey and
white matter (85..112): 0.0015 per mm in the upper row, 0.04 in the lower. Cerebrospinal fluid (a
narrow peak at 31, opacity 0.15 per mm) is blue in both. In (a) the upper image shows the ventricles;
the lower one shows the cortex and hides them. In (b), viridis from $(num "$vd_lo" 0) to $(num "$vd_hi" 0) mm behind the volume
entry (shared), the upper map reaches 0.31 inside the ventricles, a uniform region 70 to 90 mm deep;
elsewhere its rays reach it only where they graze the scalp (the rim), after many thin layers of fluid
in the sulci (green to yellow: far), or never (black). The lower map is an almost flat wall of short
distances: the rays stop in the scalp and cortex ($vd_count_high pixels reach 0.31, against $vd_count_low). At pixel (${fig6_pixel[0]}, ${fig6_pixel[1]}), over
the ventricle, the volume distance is $(num "$vd_low" 1) mm with the low opacity and $(num "$vd_high" 1) mm with the high one.

The probes at that pixel explain it. The absolute contributions are the same in both rows where the
transfer functions agree: the largest is $(num "$p6l_vabs" 3) in cell $p6l_cabs, $(num "$p6l_dabs" 0) mm deep, inside the
ventricle, which begins $(num "$p6l_entry" 0) mm deep (the run of cells with at least half that alpha). With the low
brain opacity only $(num "$p6l_beforeentry" 2) of alpha has accumulated when the ray gets there, the ventricle's cells add
$(num "$p6l_feature" 2) of the pixel's $(num "$p6l_sum" 2), and the largest additive contribution is theirs (cell $p6l_cadd,
$(num "$p6l_dadd" 0) mm). With the high brain opacity $(num "$p6h_beforeentry" 2) has accumulated in front of the ventricle, its
cells add $(num "$p6h_feature" 3), and the largest additive contribution is cell $p6h_cadd, $(num "$p6h_dadd" 0) mm deep, near
the skin. From the two images alone one cannot tell whether the brain's opacity is too high or the
feature's data range is missed by the transfer function; the absolute contributions show that the
feature is classified the same in both, and the additive ones that the lower row's brain opacity is
too high for the rays to reach it.
EOF
} >"$tmp"
mv "$tmp" "$doc"
trap - EXIT
echo "wrote $doc and $images/"
