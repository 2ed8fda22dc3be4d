#!/bin/bash
# Builds the fuzzers with clang (libFuzzer + ASan + UBSan) and runs them, splitting the time:
# the scenario parser (suite YAML) and the results.json reader (what `merge` and the report read).
#   lib/robustness/fuzz/run-fuzz.sh [SECONDS=60] [BUILD_DIR=build/fuzz]
# SECONDS is the total; each target gets half. Seeds the corpora with the shipped suites and a
# real results.json; exits non-zero when a fuzzer finds a crash (the reproducer is left in
# BUILD_DIR/fuzz-artifacts/).
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/../../.." && pwd)
build=${2:-$root/build/fuzz}
cxx=${CXX_FUZZ:-$(command -v clang++-14 || command -v clang++ || true)}
cc=${CC_FUZZ:-$(command -v clang-14 || command -v clang || true)}
[ -n "$cxx" ] || { echo "run-fuzz.sh: clang++ not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 3; }
case "$seconds" in '' | *[!0-9]*) echo "run-fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2 ;; esac
[ "$seconds" -ge 2 ] || { echo "run-fuzz.sh: SECONDS must be at least 2 (two targets), got $seconds" >&2; exit 2; }
half=$((seconds / 2))

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
  -DGAITGEN_BUILD_FUZZERS=ON -DGAITGEN_BUILD_WORLD=OFF -DGAITGEN_BUILD_TESTS=OFF -DGAITGEN_BUILD_BENCHMARKS=OFF > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log" >&2; exit 1; }
cmake --build "$build" -j2 --target robustness_scenario_fuzzer robustness_results_fuzzer
artifacts=$build/fuzz-artifacts
mkdir -p "$artifacts" "$build/fuzz-corpus" "$build/fuzz-corpus-results"
cp "$root"/robustness/suites/*.yaml "$build/fuzz-corpus"/
# A small real results.json (a controller-only suite, one traced run with an event).
cp "$root"/lib/robustness/fuzz/corpus-results/*.json "$build/fuzz-corpus-results"/

echo "run-fuzz.sh: scenario parser, $half s"
"$build/bin/robustness_scenario_fuzzer" -max_total_time="$half" -max_len=8192 -timeout=10 \
  -artifact_prefix="$artifacts/scenario-" "$build/fuzz-corpus"
echo "run-fuzz.sh: results.json reader, $((seconds - half)) s"
"$build/bin/robustness_results_fuzzer" -max_total_time="$((seconds - half))" -max_len=65536 -timeout=10 \
  -artifact_prefix="$artifacts/results-" "$build/fuzz-corpus-results"
