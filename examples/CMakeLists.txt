# Three small programs that use gaitgen as a library. Built two ways from the same sources: as
# part of gaitgen's own build (GAITGEN_BUILD_EXAMPLES, on for the top-level project), and on their
# own against an installed gaitgen, as any other project would (tests/packaging):
#
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
#
# They are built with ordinary warnings and nothing else: gaitgen's targets add no compile flags.
cmake_minimum_required(VERSION 3.25)
if(NOT TARGET gaitgen::core)
  project(gaitgen_examples LANGUAGES CXX)
  find_package(gaitgen 0.1 REQUIRED)
  set(GAITGEN_EXAMPLES_HAVE_WORLD ${gaitgen_HAVE_WORLD})
elseif(TARGET gaitgen::world)
  set(GAITGEN_EXAMPLES_HAVE_WORLD ON)
endif()

set(examples learn_gait controller_triggers)
if(GAITGEN_EXAMPLES_HAVE_WORLD)
  list(APPEND examples walk_robot)
endif()
foreach(name IN LISTS examples)
  add_executable(example_${name} ${name}.cpp)
  target_compile_features(example_${name} PRIVATE cxx_std_20)
  target_compile_options(example_${name} PRIVATE -Wall -Wextra -Wpedantic)
endforeach()
target_link_libraries(example_learn_gait PRIVATE gaitgen::core)
target_link_libraries(example_controller_triggers PRIVATE gaitgen::core)
if(GAITGEN_EXAMPLES_HAVE_WORLD)
  target_link_libraries(example_walk_robot PRIVATE gaitgen::world)
endif()

# Inside gaitgen's build with tests on, each example is also a test.
if(TARGET gaitgen AND GAITGEN_BUILD_TESTS)
  foreach(name IN LISTS examples)
    add_test(NAME example.${name} COMMAND example_${name})
    set_tests_properties(example.${name} PROPERTIES LABELS examples TIMEOUT 120)
  endforeach()
endif()
