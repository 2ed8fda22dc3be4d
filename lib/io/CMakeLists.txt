# gaitgen::io: JSON forms of results and atomic file writes. Not part of the pure core.
add_library(gaitgen_io src/files.cpp src/json.cpp)
add_library(gaitgen::io ALIAS gaitgen_io)
target_include_directories(gaitgen_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gaitgen_io PUBLIC gaitgen::core nlohmann_json::nlohmann_json fmt::fmt PRIVATE gaitgen_warnings)
