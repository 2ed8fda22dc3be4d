#!/bin/bash
# Builds the scenario-parser fuzzer with clang (libFuzzer + ASan + UBSan) and runs it.
#   robustness/fuzz/run-fuzz.sh [SECONDS=60] [BUILD_DIR=build/fuzz]
# Seeds the corpus with the shipped suites; exits non-zero when the fuzzer finds a crash
# (the reproducer is left in BUILD_DIR/fuzz-artifacts/).
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${2:-$root/build/fuzz}
cxx=${CXX_FUZZ:-$(command -v clang++-14 || command -v clang++ || true)}
cc=${CC_FUZZ:-$(command -v clang-14 || command -v clang || true)}
[ -n "$cxx" ] || { echo "run-fuzz.sh: clang++ not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 3; }
case "$seconds" in '' | *[!0-9]*) echo "run-fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2 ;; esac

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
  -DGAITGEN_BUILD_FUZZERS=ON -DGAITGEN_BUILD_WORLD=OFF -DGAITGEN_BUILD_TESTS=OFF -DGAITGEN_BUILD_BENCHMARKS=OFF > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log" >&2; exit 1; }
cmake --build "$build" -j2 --target robustness_scenario_fuzzer
corpus=$build/fuzz-corpus
artifacts=$build/fuzz-artifacts
mkdir -p "$corpus" "$artifacts"
cp "$root"/robustness/suites/*.yaml "$corpus"/
"$build/bin/robustness_scenario_fuzzer" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
  -artifact_prefix="$artifacts/" "$corpus"
