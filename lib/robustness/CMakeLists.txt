# The robustness suite (docs/robustness.md): scenario files, the event timeline, the runner (jobs, shards,
# merge, per-run isolation), re-convergence measures and the report writers.
find_package(yaml-cpp REQUIRED)

add_library(gaitgen_robustness
  src/scenario.cpp
  src/run.cpp
  src/suite_runner.cpp
  src/results_schema.cpp
  src/report.cpp
  src/replay.cpp
  src/checks.cpp
  src/compare.cpp
  src/statistics.cpp
  src/junit.cpp
  src/history.cpp)
add_library(gaitgen::robustness ALIAS gaitgen_robustness)
set_target_properties(gaitgen_robustness PROPERTIES EXPORT_NAME robustness)
target_include_directories(gaitgen_robustness PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gaitgen_robustness PUBLIC gaitgen::core gaitgen::io
  PRIVATE yaml-cpp fmt::fmt $<BUILD_INTERFACE:gaitgen_warnings>)

# The commit results name (results.json "commit"): gaitgen_git_commit (top-level CMakeLists.txt).
add_dependencies(gaitgen_robustness gaitgen_git_commit)
target_include_directories(gaitgen_robustness PRIVATE ${GAITGEN_COMMIT_INCLUDE_DIR})
target_compile_definitions(gaitgen_robustness PRIVATE GAITGEN_VERSION="${PROJECT_VERSION}")

# World scenarios need the Bullet world when it is built.
if(TARGET gaitgen::world AND EXISTS ${PROJECT_SOURCE_DIR}/lib/world/include/gaitgen/world/walker.hpp)
  target_link_libraries(gaitgen_robustness PUBLIC gaitgen::world)
  # Read by the suite's own sources only (HaveWorld() tells the rest), so not pushed onto users.
  target_compile_definitions(gaitgen_robustness PRIVATE GAITGEN_HAVE_WORLD=1)
endif()

# libFuzzer targets for the scenario parser and the results.json reader that `merge` and the
# report use (clang only; see fuzz/run-fuzz.sh).
if(GAITGEN_BUILD_FUZZERS)
  add_executable(robustness_results_fuzzer fuzz/results_fuzzer.cpp src/results_schema.cpp src/report.cpp src/checks.cpp src/replay.cpp
                                         src/statistics.cpp)
  target_include_directories(robustness_results_fuzzer PRIVATE include)
  target_link_libraries(robustness_results_fuzzer PRIVATE gaitgen::io fmt::fmt)
  target_compile_options(robustness_results_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(robustness_results_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  add_executable(robustness_scenario_fuzzer fuzz/scenario_fuzzer.cpp src/scenario.cpp)
  target_include_directories(robustness_scenario_fuzzer PRIVATE include)
  target_link_libraries(robustness_scenario_fuzzer PRIVATE gaitgen::core gaitgen::io yaml-cpp fmt::fmt)
  target_compile_options(robustness_scenario_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(robustness_scenario_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
