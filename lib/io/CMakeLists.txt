# gaitgen::io: JSON forms of the core library's results and atomic file writes. Not part of the
# pure core; knows nothing of the world (the world's JSON is in lib/world).
add_library(gaitgen_io src/data_dir.cpp src/files.cpp src/json.cpp)
add_library(gaitgen::io ALIAS gaitgen_io)
set_target_properties(gaitgen_io PROPERTIES EXPORT_NAME io)
target_include_directories(gaitgen_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gaitgen_io PUBLIC gaitgen::core nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE $<BUILD_INTERFACE:gaitgen_warnings>)
# Where the running program finds share/gaitgen (io/data_dir.hpp): relative to its own bin
# directory first, so an installed prefix can be moved; the configured prefix last.
file(RELATIVE_PATH GAITGEN_DATA_DIR_FROM_BIN
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/gaitgen)
set_source_files_properties(src/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "GAITGEN_DATA_DIR_FROM_BIN=\"${GAITGEN_DATA_DIR_FROM_BIN}\";GAITGEN_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/gaitgen\"")
