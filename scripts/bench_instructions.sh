#!/usr/bin/env bash
# Instructions executed by the rendering itself (dvr::render_spec, one thread), counted by valgrind's
# callgrind for each dvrcompare build given, side by side: a figure a shared, loaded machine cannot
# blur the way it blurs wall and CPU times. Prints the total and the functions above 2 %.
# Needs valgrind (apt-get install valgrind; not part of the build). About 100 s per build.
# Usage: scripts/bench_instructions.sh [SPEC] DVRCOMPARE ...   (SPEC default examples/specs/stent_bench.json)
set -euo pipefail
cd "$(dirname "$0")/.."
spec=examples/specs/stent_bench.json
if [ $# -gt 0 ] && [ "${1##*.}" = json ]; then spec=$1; shift; fi
[ $# -gt 0 ] || set -- build/apps/dvrcompare
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for exe in "$@"; do
    valgrind --tool=callgrind --callgrind-out-file="$out/cg" \
        --toggle-collect='dvr::render_spec(dvr::RenderSpec, dvr::Volume const&, int)' \
        "$exe" render "$spec" -o "$out/dir" --threads 1 >"$out/log" 2>&1
    rm -rf "$out/dir"
    total=$(sed -n 's/^totals: //p' "$out/cg")
    echo "$exe: $spec, one thread: $total instructions in render_spec"
    callgrind_annotate "$out/cg" 2>/dev/null | awk '/^ *[0-9,]+ +\([ 0-9.]+%\)/ && !/PROGRAM TOTALS/ {
        pct = $2; gsub(/[()%]/, "", pct); if (pct + 0 >= 2.0) { name = $0; sub(/^[^?]*\?\?\?:/, "", name); sub(/\(.*/, "", name); printf "  %6s%%  %s\n", pct, name } }'
done
