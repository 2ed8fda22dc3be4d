# Google Benchmark binaries (build/<preset>/bin/bench_*) and the fixed workloads the CI perf gate
# counts instructions of (bench_perf_workload, sources in bench/workloads/). See ci/README-perf.md.

add_executable(bench_core core_bench.cpp)
target_link_libraries(bench_core PRIVATE gaitgen::core benchmark::benchmark gaitgen_warnings)

# The world benchmarks and the walk workload exist once the Bullet world does.
set(GAITGEN_BENCH_WORLD OFF)
if(TARGET gaitgen::world AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world_bench.cpp)
  set(GAITGEN_BENCH_WORLD ON)
endif()

# The gate's workloads: deterministic programs, no timing, no threads, so valgrind's instruction
# count is a function of the code and the toolchain only.
add_executable(bench_perf_workload ${CMAKE_CURRENT_SOURCE_DIR}/workloads/workload.cpp)
target_link_libraries(bench_perf_workload PRIVATE gaitgen::core gaitgen_warnings)
if(GAITGEN_BENCH_WORLD)
  target_sources(bench_perf_workload PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/workloads/walk_workload.cpp)
  target_link_libraries(bench_perf_workload PRIVATE gaitgen::world)
  target_compile_definitions(bench_perf_workload PRIVATE GAITGEN_PERF_HAVE_WORLD=1)

  add_executable(bench_world world_bench.cpp)
  target_link_libraries(bench_world PRIVATE gaitgen::world gaitgen::core benchmark::benchmark gaitgen_warnings)
endif()

# Each record names what it was measured on (bench/bench_context.hpp): the commit, the build type
# and, at run time, the instruction set and the machine.
foreach(bench bench_core bench_world)
  if(TARGET ${bench})
    add_dependencies(${bench} gaitgen_git_commit)
    target_include_directories(${bench} PRIVATE ${GAITGEN_COMMIT_INCLUDE_DIR})
    target_compile_definitions(${bench} PRIVATE GAITGEN_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
  endif()
endforeach()

# A hash of the batch's states over a run, per CPG, preset, leg count and code path: diff its output
# before and after a change to the batch that must keep its results bit for bit (bench/batch_state_hash.cpp).
add_executable(bench_batch_hash batch_state_hash.cpp)
target_link_libraries(bench_batch_hash PRIVATE gaitgen::core gaitgen_warnings)
