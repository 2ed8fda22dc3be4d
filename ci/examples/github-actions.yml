# GitHub Actions workflow for gaitgen: copy to .github/workflows/gaitgen.yml.
#
# On every push and pull request: the tests (ci/test: release, world-less build, sanitizers; JUnit
# XML from ctest), formatting of every file and clang-tidy on the lines the commit changes (every
# file at night), the default robustness suite and the instruction-count perf gate. Every night
# (schedule) also the nightly suite and the trend pages over past nights and benchmark records.
# Runs in Debian 12, as the repository's scripts expect; ccache and the benchmark history are
# cached between runs; reports, JUnit and benchmark records are uploaded as artifacts and
# summary.md is put in the job summary. tests/ci/ci_templates_test checks this file parses and
# that every repository command it calls exists.
name: gaitgen

on:
  push:
  pull_request:
  schedule:
    - cron: "17 2 * * *"
  workflow_dispatch:

jobs:
  test:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 60
    env:
      CMAKE_CXX_COMPILER_LAUNCHER: ccache
      CCACHE_DIR: ${{ github.workspace }}/.ccache
      CCACHE_MAXSIZE: 1G
      GAITGEN_BENCH_HISTORY: ${{ github.workspace }}/bench-history
    steps:
      - name: Install git (for checkout with history)
        run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
        with:
          fetch-depth: 2  # the parent commit, for clang-tidy on the lines a change touches
      - name: Mark the checkout safe for git (container user differs)
        run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      - name: Install dependencies
        run: ci/install-deps.sh
      - name: Restore ccache and benchmark history
        uses: actions/cache@v4
        with:
          path: |
            .ccache
            bench-history
            nights
          key: gaitgen-${{ runner.os }}-${{ github.sha }}
          restore-keys: gaitgen-${{ runner.os }}-
      - name: Tests (release, world-less, sanitizers)
        run: ci/test
      - name: Formatting (every file) and clang-tidy (the lines this commit changes; every file at night)
        run: |
          ci/lint --format-only
          if [ "${{ github.event_name }}" = "schedule" ]; then ci/lint --tidy-only; else ci/lint --tidy-only --changed HEAD~1; fi
      - name: Default robustness suite
        run: build/release/bin/gaitgen robustness --out report --jobs 2
      - name: Performance gate (instruction counts; benchmark records to bench-history/)
        run: ci/perf-gate --build-dir build/release --history bench-history --json report/perf-gate.json
      - name: Nightly suite
        if: github.event_name == 'schedule' || github.event_name == 'workflow_dispatch'
        run: |
          build/release/bin/gaitgen robustness --suite robustness/suites/nightly.yaml --out "nights/$(date -u +%Y%m%dT%H%M%SZ)" --jobs 2
          build/release/bin/gaitgen robustness history nights/* --out report/nightly-history
      - name: Benchmark trend page
        if: always()
        run: ci/perf/history bench-history --out report/bench-history
      - name: Job summary
        if: always()
        run: |
          if [ -f report/summary.md ]; then cat report/summary.md >> "$GITHUB_STEP_SUMMARY"; fi
          latest=$(ls -d nights/* 2>/dev/null | tail -n 1)
          if [ -n "$latest" ] && [ -f "$latest/summary.md" ]; then cat "$latest/summary.md" >> "$GITHUB_STEP_SUMMARY"; fi
      - name: Upload report, JUnit and benchmark records
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: gaitgen-report
          path: |
            report/
            build/release/ctest-junit.xml
            build/noworld/ctest-junit.xml
            build/sanitize/ctest-junit.xml
            build/release/perf-gate/
            bench-history/
          if-no-files-found: warn
