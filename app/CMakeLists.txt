# The one `gaitgen` command line. Each subcommand lives in its own *_command.cpp.
add_executable(gaitgen
  main.cpp
  options.cpp
  learn_command.cpp
  parameters_command.cpp
  robustness_command.cpp)
target_compile_definitions(gaitgen PRIVATE GAITGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(gaitgen PRIVATE gaitgen::core gaitgen::io CLI11::CLI11 fmt::fmt gaitgen_warnings)
# Subcommands that need the world or the suite link them here once those targets exist.
# `gaitgen walk` exists only with the world (-DGAITGEN_BUILD_WORLD=OFF builds learn and robustness).
if(TARGET gaitgen::world)
  target_sources(gaitgen PRIVATE walk_command.cpp world_accuracy_command.cpp)
  target_link_libraries(gaitgen PRIVATE gaitgen::world)
  target_compile_definitions(gaitgen PRIVATE GAITGEN_APP_HAVE_WALK=1)
endif()
if(TARGET gaitgen::robustness)
  target_link_libraries(gaitgen PRIVATE gaitgen::robustness)
endif()
