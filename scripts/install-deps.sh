#!/usr/bin/env bash
# Installs the Debian 12 packages dvrcompare builds and tests with (see README "Dependencies").
# Safe to run again: apt-get skips what is already installed.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libopenimageio-dev openimageio-tools libopenexr-dev libpng-dev libglm-dev
  libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri python3-glad
  libteem-dev libnifti2-dev zlib1g-dev libbz2-dev libpugixml-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev python3  # the fuzzers and the sanitizer build (docs/reliability.md)
  llvm-14  # llvm-symbolizer: function names and lines in sanitizer reports
  python3-jsonschema  # the spec schema test (tests/schema/spec_schema_test.py)
  pybind11-dev python3-dev python3-numpy python3-pytest
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
