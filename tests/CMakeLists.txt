# One test folder per layer; each registers its tests with gtest_discover_tests.

# tests/common/spawn.hpp: starting programs from an argument vector (no shell), for every test
# folder that runs a binary (cli, ci, robustness).
add_library(gaitgen_test_spawn INTERFACE)
target_include_directories(gaitgen_test_spawn INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)

# tests/common/allocation_counter.hpp: the counting operator new of the allocation tests. An object
# library, so that the replacement operators are always linked in, never dropped as unused.
add_library(gaitgen_test_allocation_counter OBJECT common/allocation_counter.cpp)
target_include_directories(gaitgen_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(gaitgen_test_allocation_counter PRIVATE gaitgen_warnings)

add_subdirectory(core)
if(TARGET gaitgen::world)
  add_subdirectory(world)
endif()
foreach(dir robustness cli ci)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Install to a temporary prefix, run the installed `gaitgen` with the source tree hidden, and build
# examples/ against it with find_package and with pkg-config (tests/packaging/run-packaging-test).
# Reuses this build; needs the install rules and the examples' sources.
if(GAITGEN_INSTALL)
  add_test(NAME packaging
    COMMAND ${PROJECT_SOURCE_DIR}/tests/packaging/run-packaging-test ${PROJECT_BINARY_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(packaging PROPERTIES LABELS packaging TIMEOUT 900 RUN_SERIAL ON
                       ENVIRONMENT "GAITGEN_PACKAGING_WORLD=$<BOOL:${GAITGEN_BUILD_WORLD}>")
endif()
