#!/usr/bin/env bash
# Renders every bundled spec and prints the cost guard's estimate against the counted work
# (render.json's "estimate" against its "steps" and "fragments"): the factors docs/reliability.md
# quotes. Usage: scripts/cost_estimate_factors.sh [build dir] [output dir]. Several minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/cost_estimate_factors}
mkdir -p "$out"
printf '%-32s %12s %10s %12s %10s %9s\n' spec steps estimate fragments estimate memory
for spec in examples/specs/*.json examples/paper/*.json; do
    name=$(basename "$spec" .json)
    if ! "$build/apps/dvrcompare" render "$spec" -o "$out/$name" > /dev/null 2> "$out/$name.err"; then
        printf '%-32s not rendered: %s\n' "$name" "$(head -c 120 "$out/$name.err")"
        continue
    fi
    python3 - "$out/$name/render.json" "$name" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
e = r["estimate"]
ratio = lambda a, b: "%.3f" % (a / b) if b else "-"
print("%-32s %12d %10s %12d %10s %6.0f MB" % (sys.argv[2], r["steps"], ratio(e["steps"], r["steps"]),
      r["fragments"], ratio(e["fragments"], r["fragments"]), e["memory_bytes"] / 1e6))
PY
done
