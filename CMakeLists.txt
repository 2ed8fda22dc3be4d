cmake_minimum_required(VERSION 3.25)
project(gaitgen VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Self-organizing CPG-RBF gait generation and its hexapod test bench")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)

# Tests, benchmarks and examples are built by default only when gaitgen is the project being
# built, not when another project pulls it in with add_subdirectory or FetchContent.
option(GAITGEN_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(GAITGEN_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
option(GAITGEN_BUILD_EXAMPLES "Build examples/" ${PROJECT_IS_TOP_LEVEL})
option(GAITGEN_BUILD_WORLD "Build the Bullet hexapod world" ON)
option(GAITGEN_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(GAITGEN_INSTALL "Generate install rules (cmake --install)" ON)

# Warnings for every target of this project, never for its dependencies or for the programs that
# use gaitgen: linked PRIVATE and only in the build tree ($<BUILD_INTERFACE:gaitgen_warnings>).
# -Wno-psabi: the library, tests and benchmarks call simd.hpp's wide-vector helpers (always
# inlined, inside ISA-specific functions, never across a call boundary), where the ABI note of GCC
# and of Clang (the fuzz build printed it about 1800 times) does not apply.
add_library(gaitgen_warnings INTERFACE)
target_compile_options(gaitgen_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# gaitgen/version.hpp: the version as macros and constants, for programs that use the library.
set(GAITGEN_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${GAITGEN_GENERATED_INCLUDE_DIR}/gaitgen/version.hpp @ONLY)

# The build tree mirrors the installed data layout, <prefix>/share/gaitgen/{suites,models}, so
# programs in build/<preset>/bin find their data as installed ones do (lib/io/src/data_dir.cpp).
set(GAITGEN_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/gaitgen)
file(MAKE_DIRECTORY ${GAITGEN_BUILD_DATA_DIR})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/robustness/suites ${GAITGEN_BUILD_DATA_DIR}/suites SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/models ${GAITGEN_BUILD_DATA_DIR}/models SYMBOLIC)

# gaitgen/git_commit.hpp (GAITGEN_GIT_COMMIT), taken at every build, not at configure time, for
# what results and benchmark records name as their commit. Private to this build: not installed.
set(GAITGEN_COMMIT_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/commit)
add_custom_target(gaitgen_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${GAITGEN_COMMIT_INCLUDE_DIR}/gaitgen/git_commit.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake
  BYPRODUCTS ${GAITGEN_COMMIT_INCLUDE_DIR}/gaitgen/git_commit.hpp
  COMMENT "Recording the source commit")

add_subdirectory(lib/core)
add_subdirectory(lib/io)
if(GAITGEN_BUILD_WORLD)
  add_subdirectory(lib/world)
endif()
add_subdirectory(lib/robustness)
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
if(GAITGEN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GAITGEN_INSTALL)
  include(cmake/install.cmake)
endif()
