#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer, and a short run of each
# libFuzzer target: builds build-asan/ with clang (CXX=clang++, -DPGT_USE_ASAN=ON
# -DPGT_USE_UBSAN=ON -DPGT_FUZZ=ON) and runs every CTest test but the end-to-end ones: the suite
# over scenarios and seeds, the Slurm runs, and the three whole tunings of tests/evaluation/tune
# (each dozens of child runs; the code they drive is covered by the other tests). Any sanitizer
# report fails its test (halt_on_error).
#   scripts/sanitize.sh [--fuzz-seconds N] [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=6
if [[ ${1:-} == --fuzz-seconds ]]; then fuzz_seconds=$2; shift 2; fi
bash scripts/setup.sh
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
CXX=clang++ CC=clang cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-gline-tables-only" \
  -DPGT_USE_ASAN=ON -DPGT_USE_UBSAN=ON -DPGT_FUZZ=ON -DPGT_FUZZ_SECONDS="$fuzz_seconds" >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" \
  -E '^(pgt_suite|.*Slurm.*|Tune\.(FindsTheOptimumASweepFinds|SeededAndResumable|PlanPointMergeWithTwoObjectives))$' "$@"
