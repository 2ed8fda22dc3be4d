# Tests of the CI tooling: the instruction-count perf gate (ci/perf-gate) must fail on an injected
# slowdown and pass on the unchanged build. Needs the gate's workload program, so only with the
# benchmarks (bench/CMakeLists.txt defines bench_perf_workload; the Release preset builds them).
if(GAITGEN_BUILD_BENCHMARKS)
  # The same workloads with a deliberate regression compiled in (bench/workloads/workload.cpp).
  add_executable(perf_workload_slowed ${PROJECT_SOURCE_DIR}/bench/workloads/workload.cpp)
  target_compile_definitions(perf_workload_slowed PRIVATE GAITGEN_PERF_INJECTED_SLOWDOWN=1)
  target_link_libraries(perf_workload_slowed PRIVATE gaitgen::core gaitgen_warnings)

  add_executable(ci_tests perf_gate_test.cpp)
  target_link_libraries(ci_tests PRIVATE GTest::gtest_main gaitgen_test_spawn gaitgen_warnings)
  target_compile_definitions(ci_tests PRIVATE
    GAITGEN_PERF_GATE="${PROJECT_SOURCE_DIR}/ci/perf-gate"
    GAITGEN_BUILD_DIR="${CMAKE_BINARY_DIR}"
    GAITGEN_PERF_WORKLOAD="$<TARGET_FILE:bench_perf_workload>"
    GAITGEN_PERF_WORKLOAD_SLOWED="$<TARGET_FILE:perf_workload_slowed>")
  add_dependencies(ci_tests bench_perf_workload perf_workload_slowed)
  gtest_discover_tests(ci_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ci TIMEOUT 120)
endif()

# The CI templates (ci/examples/) parse and call only commands the repository has; a broken pair
# of templates must fail the same check.
add_test(NAME ci.templates COMMAND ${PROJECT_SOURCE_DIR}/tests/ci/check-ci-templates ${PROJECT_SOURCE_DIR})
add_test(NAME ci.templates_broken_are_rejected
  COMMAND ${PROJECT_SOURCE_DIR}/tests/ci/check-ci-templates ${CMAKE_CURRENT_SOURCE_DIR}/data/broken-templates)
set_tests_properties(ci.templates_broken_are_rejected PROPERTIES WILL_FAIL TRUE)
# ci/perf/history: the benchmark trend page, checked in headless Chromium.
add_test(NAME ci.perf_history COMMAND ${PROJECT_SOURCE_DIR}/tests/ci/check-perf-history ${CMAKE_CURRENT_BINARY_DIR}/perf-history-test)
set_tests_properties(ci.templates ci.templates_broken_are_rejected ci.perf_history PROPERTIES LABELS ci TIMEOUT 180)

# gaitgen with a recovery regression compiled in (lib/robustness/src/run.cpp under
# GAITGEN_INJECTED_RECOVERY_REGRESSION: every event also cuts kappa and kappa_relative to a third and
# switches off period_jump and period_drift), for the robustness
# gate's test (robustness_gate_test.cpp). Its run.cpp object takes the place of the library's; the
# app sources compile with gaitgen's own flags.
add_library(robustness_run_regressed OBJECT ${PROJECT_SOURCE_DIR}/lib/robustness/src/run.cpp)
target_compile_definitions(robustness_run_regressed PRIVATE GAITGEN_INJECTED_RECOVERY_REGRESSION=1)
# The world, as the library's own run.cpp has it when the build has one (lib/robustness/CMakeLists.txt):
# without it the regressed program would fail every world run instead of recovering worse there.
if(TARGET gaitgen::world)
  target_compile_definitions(robustness_run_regressed PRIVATE GAITGEN_HAVE_WORLD=1)
endif()
target_link_libraries(robustness_run_regressed PRIVATE gaitgen::robustness fmt::fmt gaitgen_warnings)
get_target_property(gaitgen_app_sources gaitgen SOURCES)
list(TRANSFORM gaitgen_app_sources PREPEND ${PROJECT_SOURCE_DIR}/app/)
add_executable(gaitgen_recovery_regressed ${gaitgen_app_sources} $<TARGET_OBJECTS:robustness_run_regressed>)
get_target_property(gaitgen_app_definitions gaitgen COMPILE_DEFINITIONS)
get_target_property(gaitgen_app_libraries gaitgen LINK_LIBRARIES)
target_compile_definitions(gaitgen_recovery_regressed PRIVATE ${gaitgen_app_definitions})
target_link_libraries(gaitgen_recovery_regressed PRIVATE ${gaitgen_app_libraries})

add_executable(robustness_gate_tests robustness_gate_test.cpp)
target_link_libraries(robustness_gate_tests PRIVATE gaitgen::robustness gaitgen::io GTest::gtest_main fmt::fmt gaitgen_test_spawn
                      gaitgen_warnings)
target_compile_definitions(robustness_gate_tests PRIVATE
  GAITGEN_BINARY="$<TARGET_FILE:gaitgen>"
  GAITGEN_REGRESSED_BINARY="$<TARGET_FILE:gaitgen_recovery_regressed>"
  GAITGEN_ROBUSTNESS_GATE="${PROJECT_SOURCE_DIR}/ci/robustness-gate"
  GAITGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(robustness_gate_tests gaitgen gaitgen_recovery_regressed)
gtest_discover_tests(robustness_gate_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ci TIMEOUT 600)
