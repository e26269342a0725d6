#!/usr/bin/env bash
# Builds the whole test suite with clang 14 as build type Sanitize (AddressSanitizer,
# UndefinedBehaviorSanitizer, the DVR_DCHECK debug checks and assert() on) into build-sanitize/ and
# runs it with ctest (the fuzz programs are built there too, so that CI fuzzes this build with
# `scripts/fuzz.sh --ci --build build-sanitize`); GL tests included (llvmpipe and softpipe;
# suppressions in tests/sanitizers/, one reason per entry). Then scripts/compiler_bits.sh checks
# that this clang build renders the same bits as the GCC build in build/ when that exists.
#   scripts/sanitize.sh [--ci] [CTEST_ARGUMENTS...]
# --ci: leave out the tests listed in tests/sanitizers/ci_excluded.txt (each with its reason: the
# slowest under the sanitizers), as CI does (.ci/run). Extra arguments go to ctest (e.g. -R core_tests).
set -euo pipefail
cd "$(dirname "$0")/.."
ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
fi
# On a CPU with FMA, let clang use it: its rendering must still match the GCC build (x86-64
# baseline, no FMA) bit for bit, which holds only while -ffp-contract=off keeps a*b+c unfused.
arch_flags=""
if grep -qw fma /proc/cpuinfo 2>/dev/null; then arch_flags="-mfma"; fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
start=$SECONDS
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DDVR_BUILD_BENCHMARKS=OFF -DCMAKE_C_FLAGS="$arch_flags" \
  -DCMAKE_CXX_FLAGS="$arch_flags" -DDVR_BUILD_FUZZERS=ON "${launcher[@]}" >/dev/null
cmake --build build-sanitize -j"$(nproc)"
echo "sanitize: build: $((SECONDS - start)) s"

supp="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_odr_violation=2"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
# Readable stacks in reports (Debian's llvm-14 package).
if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer; fi
export EGL_LOG_LEVEL=fatal
excluded=()
if [ $ci -eq 1 ]; then
  names=$(sed -e 's/#.*//' -e 's/[[:space:]]*$//' -e '/^$/d' "$supp/ci_excluded.txt" | paste -sd'|')
  excluded=(-E "^($names)\$")
  echo "sanitize: --ci: leaving out the $(echo "$names" | tr '|' '\n' | wc -l) tests of tests/sanitizers/ci_excluded.txt"
fi
start=$SECONDS
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" --timeout 1200 "${excluded[@]}" "$@"
echo "sanitize: tests: $((SECONDS - start)) s"

if [ -x build/apps/dvrcompare ]; then
  start=$SECONDS
  bash scripts/compiler_bits.sh build/apps/dvrcompare build-sanitize/apps/dvrcompare
  echo "sanitize: compiler_bits: $((SECONDS - start)) s"
fi
