add_library(gaitgen_core
  src/controller.cpp
  src/parameters.cpp
  src/controller_batch.cpp
  src/controller_batch_avx512.cpp
  src/controller_variants.cpp
  src/reference_controller.cpp
  src/convergence.cpp
  src/cpg.cpp
  src/gait_pattern.cpp
  src/learner.cpp
  src/measures.cpp
  src/random.cpp)
add_library(gaitgen::core ALIAS gaitgen_core)
set_target_properties(gaitgen_core PROPERTIES EXPORT_NAME core OUTPUT_NAME gaitgen_core)
target_include_directories(gaitgen_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${GAITGEN_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gaitgen_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:gaitgen_warnings>)
target_compile_features(gaitgen_core PUBLIC cxx_std_20)
# Eigen aligns its fixed-size types (LegVector, inside every parameter and state struct) to the
# widest vector of the instruction set a translation unit is compiled for: 16 bytes by default, 32
# with AVX, 64 with AVX-512. So a program built with -mavx2 or -march=native saw other struct
# layouts than the library it linked (GaitPattern 4800 bytes, aligned to 32 or 64, against the
# library's 4768 aligned to 16), and every struct passed between them was read at the wrong
# offsets. Pinned to the default's 16 for the library and every program that uses it, here and in
# gaitgen.pc; tests/core/layout_test.cpp checks it.
target_compile_definitions(gaitgen_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
# The vectorised hot paths (simd.hpp) take square roots lane by lane; without errno to set, each
# is one sqrt instruction and the lanes vectorise, instead of a compare and a possible call to
# sqrt per lane. No code here reads errno after a math function. PRIVATE: every function that
# runs on vectors is compiled here (the learner's legs, ControllerBatch's step paths), none in a
# program that includes the headers, so users need no flag.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gaitgen_core PRIVATE -fno-math-errno)
endif()
# The coupled network's step is compiled per ISA for its vector divisions only; without FMA
# contraction every path gives the same bits, and with coupling 0 oscillator 0 is bit for bit the
# plain Matsuoka oscillator on every path (tests/core/cpg_test.cpp).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/cpg.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
# The batch's AVX-512 step paths, compiled for AVX-512 as a whole so that their masks stay in mask
# registers (src/controller_batch_avx512.cpp says why; the file holds nothing else, which
# tests/core/check-avx512-codegen checks). They run only where BestBatchIsa finds AVX-512. -mfma:
# every AVX-512 F processor has it, and Eigen's headers refuse AVX-512 F without it. GCC only (the
# masks are GCC's matter; clang never split them, and the check runs for GCC), and not in Debug
# builds: unoptimised, GCC emits header functions out of line, which the check would find.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(src/controller_batch_avx512.cpp PROPERTIES COMPILE_OPTIONS
                              "$<$<NOT:$<CONFIG:Debug>>:-mavx512f>;$<$<NOT:$<CONFIG:Debug>>:-mavx512dq>;$<$<NOT:$<CONFIG:Debug>>:-mfma>")
endif()
