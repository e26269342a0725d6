#!/usr/bin/env bash
# Writes the documents generated from the code: docs/spec.schema.json and docs/spec.md from the spec's
# description (core/spec_description.cpp), docs/study.schema.json and docs/study_file.md from the study
# file's (compare/study_description.cpp). The tests docs_spec_*_current and docs_study_*_current fail
# when they are stale.
# Usage: scripts/generate_docs.sh [path/to/dvrcompare]   (default build/apps/dvrcompare)
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${1:-build/apps/dvrcompare}"
"$exe" schema spec > docs/spec.schema.json
"$exe" schema spec --markdown > docs/spec.md
"$exe" schema study > docs/study.schema.json
"$exe" schema study --markdown > docs/study_file.md
echo "wrote docs/spec.schema.json, docs/spec.md, docs/study.schema.json, docs/study_file.md"
