# GitLab CI job for gaitgen: copy to .gitlab-ci.yml (or include it).
#
# On every pipeline: the tests (ci/test; ctest's JUnit XML is shown in the merge request), the
# default robustness suite and the instruction-count perf gate. In scheduled pipelines also the
# nightly suite and the trend pages over past nights and benchmark records. ccache and the
# benchmark history are cached; reports, JUnit and benchmark records are artifacts. GitLab has no
# job summary: summary.md is printed at the end of the job log and exposed as an artifact in the
# merge request ("gaitgen summary"). tests/ci/ci_templates_test checks this file parses and that
# every repository command it calls exists.
gaitgen:
  image: debian:12
  timeout: 60m
  variables:
    CMAKE_CXX_COMPILER_LAUNCHER: ccache
    CCACHE_DIR: "$CI_PROJECT_DIR/.ccache"
    CCACHE_MAXSIZE: 1G
    GAITGEN_BENCH_HISTORY: "$CI_PROJECT_DIR/bench-history"
    GIT_DEPTH: "0"
  cache:
    key: gaitgen
    paths:
      - .ccache/
      - bench-history/
      - nights/
  before_script:
    - ci/install-deps.sh
  script:
    - ci/test
    - ci/lint --format-only
    - |
      if [ "$CI_PIPELINE_SOURCE" = "schedule" ]; then ci/lint --tidy-only; else ci/lint --tidy-only --changed HEAD~1; fi
    - build/release/bin/gaitgen robustness --out report --jobs 2
    - ci/perf-gate --build-dir build/release --history bench-history --json report/perf-gate.json
    - |
      if [ "$CI_PIPELINE_SOURCE" = "schedule" ]; then
        build/release/bin/gaitgen robustness --suite robustness/suites/nightly.yaml --out "nights/$(date -u +%Y%m%dT%H%M%SZ)" --jobs 2
        build/release/bin/gaitgen robustness history nights/* --out report/nightly-history
      fi
  after_script:
    - ci/perf/history bench-history --out report/bench-history || true
    - cat report/summary.md || true
  artifacts:
    when: always
    expose_as: gaitgen summary
    paths:
      - report/
      - build/release/ctest-junit.xml
      - build/release/perf-gate/
      - bench-history/
    reports:
      junit:
        - build/release/ctest-junit.xml
        - build/noworld/ctest-junit.xml
