add_library(gaitgen_core
  src/controller.cpp
  src/controller_variants.cpp
  src/reference_controller.cpp
  src/convergence.cpp
  src/cpg.cpp
  src/gait_pattern.cpp
  src/learner.cpp
  src/measures.cpp
  src/random.cpp)
add_library(gaitgen::core ALIAS gaitgen_core)
target_include_directories(gaitgen_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gaitgen_core PUBLIC Eigen3::Eigen PRIVATE gaitgen_warnings)
target_compile_features(gaitgen_core PUBLIC cxx_std_20)
# The vectorised hot paths (simd.hpp) take square roots lane by lane; without errno to set, each
# is one sqrt instruction and the lanes vectorise, instead of a compare and a possible call to
# sqrt per lane. No code here reads errno after a math function. PUBLIC: the batch and the leg
# functions are header templates compiled in the includer.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gaitgen_core PUBLIC -fno-math-errno)
endif()
# simd.hpp's vectors of 32 and 64 bytes never cross a call boundary (its helpers are always
# inlined into ISA-specific functions), so GCC's ABI note about passing them does not apply.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(gaitgen_core PUBLIC -Wno-psabi)
endif()
# The coupled network's step is compiled per ISA for its vector divisions only; without FMA
# contraction every path gives the same bits, and with coupling 0 oscillator 0 is bit for bit the
# plain Matsuoka oscillator on every path (tests/core/cpg_test.cpp).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/cpg.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
