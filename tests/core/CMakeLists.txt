# Tests of gaitgen::core, one file per unit of the library.
set(GAITGEN_CORE_TESTS
  circle_test.cpp
  convergence_test.cpp)
add_executable(core_tests ${GAITGEN_CORE_TESTS})
target_link_libraries(core_tests PRIVATE gaitgen::core GTest::gtest_main gaitgen_warnings)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
