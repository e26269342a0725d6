#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang 14 (ASan + UBSan, debug checks on) into
# build-fuzz/ and runs each for SECONDS (default 60), starting from seeds made from data/ and
# examples/specs plus the corpus earlier runs kept in <build>/corpus/<target>/.
#   scripts/fuzz.sh [--ci] [--build DIR] [SECONDS] [TARGET...]   targets: nrrd nifti raw condition spec study
# --ci: 30 seconds per target unless SECONDS is given. --build DIR: use the fuzz programs of a build
# configured with -DDVR_BUILD_FUZZERS=ON (scripts/sanitize.sh makes build-sanitize so) instead of
# configuring build-fuzz/. A crash, hang (> 10 s on one input), leak or
# an input over the 2 GB memory limit stops that target and leaves the input in
# <build>/artifacts/<target>/ (log: <build>/fuzz_<target>.log); the script then exits 1. Add such an input under
# tests/fuzz/<target>/ once fixed: the test suite replays those.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
if [ "${1:-}" = "--ci" ]; then
  seconds=30
  shift
fi
build=build-fuzz
if [ "${1:-}" = "--build" ]; then
  build=$2
  shift 2
fi
if [[ "${1:-}" =~ ^[0-9]+$ ]]; then
  seconds=$1
  shift
fi
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(nrrd nifti raw condition spec study); fi

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
if [ "$build" = build-fuzz ]; then
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_C_COMPILER=clang-14 \
    -DCMAKE_CXX_COMPILER=clang++-14 -DDVR_BUILD_FUZZERS=ON -DDVR_BUILD_TESTS=OFF \
    -DDVR_BUILD_BENCHMARKS=OFF -DDVR_WITH_GL=OFF "${launcher[@]}" >/dev/null
fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

rm -rf $build/seeds
python3 fuzz/make_seeds.py $build/seeds
# The sanitizer suppressions of scripts/sanitize.sh (each with its reason): third-party leaks only.
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizers/ubsan.supp"
if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer; fi
status=0
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t" "$build/seeds/$t"
  dict=()
  if [ -f "fuzz/$t.dict" ]; then dict=(-dict="fuzz/$t.dict"); fi
  # Kept regressions are seeds too: a fixed bug stays fixed under mutation.
  regressions=()
  if [ -d "tests/fuzz/$t" ]; then regressions=("tests/fuzz/$t"); fi
  echo "fuzz_$t: ${seconds} s"
  if ! "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=16384 -print_final_stats=1 "${dict[@]}" -artifact_prefix="$build/artifacts/$t/" \
      "$build/corpus/$t" "$build/seeds/$t" "${regressions[@]}" >"$build/fuzz_$t.log" 2>&1; then
    echo "fuzz_$t: FOUND A PROBLEM ($build/fuzz_$t.log, $build/artifacts/$t/):"
    grep -E "ERROR|SUMMARY|==[0-9]+==|check failed|Test unit written" "$build/fuzz_$t.log" | head -20 || true
    status=1
  else
    grep -E "stat::number_of_executed_units|cov: " "$build/fuzz_$t.log" | tail -2
  fi
done
exit $status
