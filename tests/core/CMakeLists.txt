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
  legs_test.cpp
  measures_test.cpp
  parameters_test.cpp
  phase_organizer_test.cpp
  pivot_neuron_test.cpp
  random_test.cpp
  rbf_layer_test.cpp
  simd_test.cpp)
target_link_libraries(core_tests PRIVATE gaitgen::core GTest::gtest_main gaitgen_warnings)
# parameters_test.cpp compares the README's parameter table with the registry.
target_compile_definitions(core_tests PRIVATE GAITGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# Separate binary: it replaces the global operator new to count allocations.
add_executable(core_allocation_tests allocation_test.cpp)
target_link_libraries(core_allocation_tests PRIVATE gaitgen::core gaitgen_test_allocation_counter GTest::gtest_main gaitgen_warnings)
gtest_discover_tests(core_allocation_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
