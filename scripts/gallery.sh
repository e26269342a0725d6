#!/usr/bin/env bash
# The gallery: one scene per bundled volume (the CT stent, the MRI head, the imide molecule), rendered
# by every algorithm of Table 1, copied to docs/images/gallery/<volume>_<preset>.png, and
# docs/gallery.md with the pictures, what each preset resolved to and the render times.
#
#   scripts/gallery.sh [BUILD_DIR] [--strict]
#
# BUILD_DIR (default: build) holds apps/dvrcompare. The scenes are examples/paper/gallery_<volume>.json;
# each picture is that spec with algorithm.preset replaced (the specs are written to out/gallery/specs).
# A preset that fails to render (a backend without it, for example) is listed
# in the table with its error message and the script goes on; --strict makes any failure exit 1.
# Environment: GALLERY_OUT (default out/gallery) for the render directories, DVR_THREADS (default 0:
# all cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

build_dir="build"
strict=0
for arg in "$@"; do
  case "$arg" in
    --strict) strict=1 ;;
    -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) build_dir="$arg" ;;
  esac
done
dvr="$build_dir/apps/dvrcompare"
if [ ! -x "$dvr" ]; then
  echo "gallery.sh: $dvr not found; build it first:" >&2
  echo "  cmake -S . -B $build_dir -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build $build_dir --target dvrcompare -j2" >&2
  exit 2
fi
out="${GALLERY_OUT:-out/gallery}"
threads="${DVR_THREADS:-0}"
images="${GALLERY_IMAGES:-docs/images/gallery}"
doc="${GALLERY_DOC:-docs/gallery.md}"

volumes=(stent mri_head imide)
presets=(raycast raycast_cellface volume_texture shear_warp coherent_projection splatting reference)
declare -A volume_title=(
  [stent]="CT stent"
  [mri_head]="MRI head"
  [imide]="molecule (imide)"
)
declare -A volume_about=(
  [stent]="\`data/ct_stent.nrrd\`, CT of a stented abdominal aorta, 128 x 128 x 256, int16 0..2000. Soft tissue transparent, bone (250..850) ivory and faint, the stent wires (950 and up) gold and nearly opaque; seen from the front left, a little from above."
  [mri_head]="\`data/mri_head_ch2.nii.gz\`, T1 MRI of a head (Colin27), 181 x 217 x 181, uint8. Grey and white matter (85..115) salmon at 0.035..0.08 per mm, so the cortex shows its gyri; cerebrospinal fluid (around 31) faint blue; seen from the left."
  [imide]="\`data/imide_potential.nrrd\`, electrostatic potential of an imide molecule, 23 x 43 x 48, spacing 0.4. High potential (the atoms) red, negative potential (two lobes) blue, near-zero transparent: \`examples/specs/imide.json\`, slightly closer."
)

# One value of a JSON file that dvrcompare wrote: KEY is a dotted path (tools/json_flat.awk).
json_get() {
  awk -f tools/json_flat.awk "$1" | awk -v k="$2" '!found && index($0, k "=") == 1 { print substr($0, length(k) + 2); found = 1 }'
}
# Markdown table cells must not hold a bare |.
md_escape() { sed 's/|/\\|/g' <<<"$1"; }

mkdir -p "$out/specs" "$images"
declare -A seconds=() failure=() resolved_of_preset=()
failures=0
for volume in "${volumes[@]}"; do
  base="$root/examples/paper/gallery_$volume.json"
  for preset in "${presets[@]}"; do
    name="${volume}_$preset"
    spec="$out/specs/$name.json"
    printf '{\n  "base": "%s",\n  "algorithm": { "preset": "%s" }\n}\n' "$base" "$preset" >"$spec"
    rm -f "$images/$name.png"
    if message="$("$dvr" render "$spec" -o "$out/$name" -j "$threads" 2>&1 >/dev/null)"; then
      cp "$out/$name/image.png" "$images/$name.png"
      seconds[$name]="$(json_get "$out/$name/render.json" seconds)"
      [ -n "${resolved_of_preset[$preset]:-}" ] || resolved_of_preset[$preset]="$out/$name/spec.resolved.json"
      printf '%-32s %8.3f s\n' "$name" "${seconds[$name]}"
    else
      failures=$((failures + 1))
      message="$(head -n 1 <<<"$message")"
      message="${message#dvrcompare: }"
      message="${message#"$spec": }"
      failure[$name]="$message"
      printf '%-32s not rendered: %s\n' "$name" "$message"
    fi
  done
done

cpu="$(sed -n 's/^model name[[:space:]]*: //p;T;q' /proc/cpuinfo 2>/dev/null || true)"
cores="$(nproc 2>/dev/null || echo '?')"
thread_text="all $cores cores"
[ "$threads" = 0 ] || thread_text="$threads threads"

tmp="$doc.tmp.$$"
trap 'rm -f "$tmp"' EXIT
{
  echo "# Gallery: every algorithm of Table 1 on the bundled volumes"
  echo
  echo "One scene per volume, rendered by each preset (the paper's Table 1) with nothing else changed: the"
  echo "volume, transfer function and view are those of \`examples/paper/gallery_<volume>.json\`, and each"
  echo "preset fills its own data model, interpolation, scan conversion and sampling pattern. 256 x 256"
  echo "pixels, premultiplied RGBA over black. Written by \`scripts/gallery.sh\`; the times are"
  echo "\`render.json\`'s \`seconds\` (the rendering alone, no loading or writing) on ${cpu:-this machine}, $thread_text;"
  echo "one run each, so on a busy machine they vary by tens of percent (\`bench/\` has the careful timings)."
  echo
  for volume in "${volumes[@]}"; do
    echo "- **${volume_title[$volume]}**: ${volume_about[$volume]}"
  done
  echo
  printf '| preset | data model, interpolation, scan conversion, sampling |'
  for volume in "${volumes[@]}"; do printf ' %s |' "${volume_title[$volume]}"; done
  printf '\n|---|---|'
  for volume in "${volumes[@]}"; do printf -- '---|'; done
  printf '\n'
  for preset in "${presets[@]}"; do
    axes="&mdash;"
    if [ -n "${resolved_of_preset[$preset]:-}" ]; then
      r="${resolved_of_preset[$preset]}"
      axes="$(json_get "$r" volume.data_model), $(json_get "$r" algorithm.interpolation), $(json_get "$r" algorithm.scan_conversion), $(json_get "$r" algorithm.sampling)"
    fi
    printf '| `%s` | %s |' "$preset" "$axes"
    for volume in "${volumes[@]}"; do
      name="${volume}_$preset"
      if [ -n "${seconds[$name]:-}" ]; then
        printf ' ![%s, %s](images/gallery/%s.png)<br>%.2f s |' "${volume_title[$volume]}" "$preset" "$name" "${seconds[$name]}"
      else
        printf ' not rendered: %s |' "$(md_escape "${failure[$name]}")"
      fi
    done
    printf '\n'
  done
  echo
  echo "Render one picture again with its spec, for example:"
  echo
  echo '```sh'
  echo "build/apps/dvrcompare render out/gallery/specs/mri_head_coherent_projection.json -o out/mri_cp"
  echo "# or: compare two presets on the same scene, with difference images and MSE/RMSE per channel"
  echo "build/apps/dvrcompare compare out/gallery/specs/imide_raycast.json out/gallery/specs/imide_shear_warp.json -o out/imide_rc_sw"
  echo '```'
  echo
  echo "Regenerate this page and its pictures with \`scripts/gallery.sh [BUILD_DIR]\`."
} >"$tmp"
mv "$tmp" "$doc"
trap - EXIT
echo "wrote $doc and $images/ ($failures of $(( ${#volumes[@]} * ${#presets[@]} )) renderings not available)"
if [ "$strict" = 1 ] && [ "$failures" -gt 0 ]; then exit 1; fi
exit 0
