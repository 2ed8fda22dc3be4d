add_library(gaitgen_core
  src/controller.cpp
  src/convergence.cpp
  src/cpg.cpp
  src/gait_pattern.cpp
  src/measures.cpp
  src/random.cpp)
add_library(gaitgen::core ALIAS gaitgen_core)
target_include_directories(gaitgen_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gaitgen_core PUBLIC Eigen3::Eigen PRIVATE gaitgen_warnings)
target_compile_features(gaitgen_core PUBLIC cxx_std_20)
