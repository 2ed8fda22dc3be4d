# Tests of gaitgen::core, one file per unit of the library.
add_executable(core_tests
  circle_test.cpp
  controller_batch_test.cpp
  controller_test.cpp
  controller_variants_test.cpp
  reference_controller_test.cpp
  robust_preset_test.cpp
  convergence_test.cpp
  cpg_test.cpp
  frequency_estimator_test.cpp
  gait_pattern_test.cpp
  layout_probe.cpp
  layout_test.cpp
  legs_test.cpp
  measures_test.cpp
  parameters_test.cpp
  period_drift_test.cpp
  phase_organizer_test.cpp
  pivot_neuron_test.cpp
  random_test.cpp
  rbf_layer_test.cpp
  simd_test.cpp
  trigger_confirm_test.cpp)
target_link_libraries(core_tests PRIVATE gaitgen::core GTest::gtest_main gaitgen_warnings)
# parameters_test.cpp compares the README's parameter table with the registry.
target_compile_definitions(core_tests PRIVATE GAITGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
# layout_test.cpp compares the structs' layouts with those of a file compiled for AVX-512.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(layout_probe.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mfma")
endif()

# Separate binary: it replaces the global operator new to count allocations.
add_executable(core_allocation_tests allocation_test.cpp)
target_link_libraries(core_allocation_tests PRIVATE gaitgen::core gaitgen_test_allocation_counter GTest::gtest_main gaitgen_warnings)
gtest_discover_tests(core_allocation_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# The batch's AVX-512 steps are vector code (the perf gate's valgrind cannot run AVX-512): a
# disassembly check of the library, on x86-64 GCC builds (check-avx512-codegen says why).
# Also that the object compiled for AVX-512 as a whole has no AVX code outside its step functions.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_OBJDUMP)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME core.avx512_codegen COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check-avx512-codegen
                                              $<TARGET_FILE:gaitgen_core> ${CMAKE_OBJDUMP})
    set_tests_properties(core.avx512_codegen PROPERTIES LABELS core)
  endif()
endif()
