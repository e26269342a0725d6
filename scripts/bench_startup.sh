#!/usr/bin/env bash
# Start-up and whole-process cost of the dvrcompare command, side by side for one or more builds:
# `dvrcompare --help` (wall time, max RSS, shared libraries loaded) and `dvrcompare render` of
# examples/specs/stent_bench.json (whole process against the load, render and write times the
# command itself prints). Medians of RUNS runs (default 7).
# Usage: scripts/bench_startup.sh [DVRCOMPARE ...]   (default build/apps/dvrcompare)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-7}
binaries=("$@")
[ ${#binaries[@]} -gt 0 ] || binaries=(build/apps/dvrcompare)
spec=examples/specs/stent_bench.json
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores, $runs runs each (medians)"
for exe in "${binaries[@]}"; do
    libraries=$(LD_DEBUG=libs "$exe" --help 2>&1 >/dev/null | grep -c 'calling init:' || true)
    : >"$out/help"
    for _ in $(seq "$runs"); do
        /usr/bin/time -f "%e %M" -o "$out/t" "$exe" --help >/dev/null
        cat "$out/t" >>"$out/help"
    done
    help_s=$(cut -d' ' -f1 "$out/help" | median)
    help_kb=$(cut -d' ' -f2 "$out/help" | median)
    : >"$out/render"
    for _ in $(seq "$runs"); do
        rm -rf "$out/dir"
        /usr/bin/time -f "%e %M" -o "$out/t" "$exe" render "$spec" -o "$out/dir" --threads 2 >"$out/log"
        # "times: spec and volume loaded in L s, rendered in R s, written in W s" (absent in old builds)
        parts=$(sed -n 's/^times: spec and volume loaded in \([0-9.]*\) s, rendered in \([0-9.]*\) s, written in \([0-9.]*\) s$/\1 \2 \3/p' "$out/log")
        echo "$(cat "$out/t") ${parts:-nan nan nan}" >>"$out/render"
    done
    whole=$(cut -d' ' -f1 "$out/render" | median)
    rss=$(cut -d' ' -f2 "$out/render" | median)
    load=$(cut -d' ' -f3 "$out/render" | median)
    render=$(cut -d' ' -f4 "$out/render" | median)
    write=$(cut -d' ' -f5 "$out/render" | median)
    echo "$exe"
    echo "  --help: ${help_s} s, ${help_kb} KB max RSS, ${libraries} shared libraries initialised"
    echo "  render $spec: whole process ${whole} s (${rss} KB); load ${load} s + render ${render} s + write ${write} s"
    awk -v w="$whole" -v l="$load" -v r="$render" -v x="$write" 'BEGIN {
        if (l != "nan") printf "  whole process minus (load + render + write): %.3f s\n", w - l - r - x }'
done
