# Tests of the robustness suite, one file per unit (scenario, run, suite_runner, report) plus the
# Slurm array run. They drive the real `gaitgen` binary where separate processes are the point.
add_executable(robustness_tests
  scenario_test.cpp
  run_test.cpp
  suite_runner_test.cpp
  report_test.cpp
  results_schema_test.cpp
  slurm_test.cpp
  replay_test.cpp
  statistics_test.cpp
  checks_test.cpp
  compare_test.cpp
  junit_test.cpp
  expect_test.cpp
  exit_code_test.cpp
  history_test.cpp
  output_paths_test.cpp
  trigger_confirm_test.cpp)
target_link_libraries(robustness_tests PRIVATE gaitgen::robustness gaitgen::io GTest::gtest_main fmt::fmt gaitgen_test_spawn
                      gaitgen_warnings)
add_dependencies(robustness_tests gaitgen)
target_compile_definitions(robustness_tests PRIVATE
  GAITGEN_BINARY="$<TARGET_FILE:gaitgen>"
  GAITGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(robustness_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240 LABELS robustness)
