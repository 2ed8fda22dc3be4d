cmake_minimum_required(VERSION 3.25)
project(gaitgen VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Self-organizing CPG-RBF gait generation and its hexapod test bench")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(GAITGEN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GAITGEN_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(GAITGEN_BUILD_WORLD "Build the Bullet hexapod world" ON)
option(GAITGEN_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# Warnings for every target of this project, never for its dependencies.
add_library(gaitgen_warnings INTERFACE)
target_compile_options(gaitgen_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(lib/core)
add_subdirectory(lib/io)
if(GAITGEN_BUILD_WORLD)
  add_subdirectory(lib/world)
endif()
add_subdirectory(robustness)
add_subdirectory(app)
# The Python package gaitgen (pybind11), when pybind11 is installed.
add_subdirectory(python)

if(GAITGEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(GAITGEN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
