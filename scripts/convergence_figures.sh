#!/usr/bin/env bash
# Writes the measured orders of docs/convergence.md (the Summary's "measured" column and the
# "Measured tables" section) from build/bench/convergence_bench, so the page quotes what the current
# binary measures; scripts/check_figures.sh checks that it does.
#
#   scripts/convergence_figures.sh [BUILD_DIR]        (CONVERGENCE_DOC=path writes elsewhere)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${1:-build}"
bench="$build_dir/bench/convergence_bench"
if [ ! -x "$bench" ]; then
  echo "convergence_figures.sh: $bench not found; build it first: cmake --build $build_dir --target convergence_bench" >&2
  exit 2
fi
"$bench" >"${TMPDIR:-/tmp}/convergence_bench.$$.md"
python3 - "${TMPDIR:-/tmp}/convergence_bench.$$.md" docs/convergence.md "${CONVERGENCE_DOC:-docs/convergence.md}" <<'PY'
import re, sys
tables = open(sys.argv[1]).read()
page = open(sys.argv[2]).read()
# Each section of the bench's output: its heading, the RMS orders between levels and the fitted RMS order.
sections = {}
for block in re.split(r'^### ', tables, flags=re.M)[1:]:
    heading = block.splitlines()[0]
    orders = [row.split('|')[3].strip() for row in block.splitlines() if re.match(r'^\| [0-9.]+ \|', row)][1:]
    fit = re.search(r'RMS (-?[0-9.]+), max', block).group(1)
    sections[heading.split(',')[0]] = (orders, fit)
def measured(key, per_level):
    orders, fit = sections[key]
    return f"{', '.join(orders)} (fit {fit})" if per_level else fit
# The Summary's rows, by the bench section that measures each; cell-size series list every ratio.
rows = {
    '`raycast`': ('raycast (left Riemann sum)', False),
    '`volume_texture`': ('volume_texture (left Riemann sum)', False),
    '`raycast_cellface` `average_data`': ('raycast_cellface average_data', True),
    '`raycast_cellface` `average_color`': ('raycast_cellface average_color', True),
    '`raycast_cellface` `preintegrated`': ('raycast_cellface preintegrated', True),
    '`shear_warp`': ('shear_warp', False),
    '`coherent_projection`': ('coherent_projection average_data (top_left', False),
    '`coherent_projection` vs `raycast_cellface`': ('coherent_projection against raycast_cellface (both average_data)', False),
}
out = []
for line in page.splitlines():
    cells = line.split(' | ')
    name = cells[0].lstrip('| ').strip() if line.startswith('| `') else None
    if name in rows and len(cells) >= 5:
        key, per_level = rows[name]
        match = [k for k in sections if k.startswith(key)]
        cells[3] = measured(match[0], per_level)
        line = ' | '.join(cells)
    out.append(line)
page = '\n'.join(out) + '\n'
head = page.split('## Measured tables\n')[0]
generated = ("## Measured tables\n\nWritten by `scripts/convergence_figures.sh` from `build/bench/convergence_bench`\n"
             "(Release); the errors are deterministic, the same for any thread count.\n\n"
             + re.sub(r'^### ', '#### ', tables, flags=re.M))
open(sys.argv[3], 'w').write(head + generated)
PY
rm -f "${TMPDIR:-/tmp}/convergence_bench.$$.md"
echo "wrote ${CONVERGENCE_DOC:-docs/convergence.md}"
