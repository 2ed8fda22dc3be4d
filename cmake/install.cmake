# Install rules: libraries with their headers and an exported CMake package (find_package(gaitgen)
# gives gaitgen::core, gaitgen::io, gaitgen::robustness and, when built, gaitgen::world), a
# pkg-config file, the `gaitgen` command and its data (share/gaitgen/{suites,models}).
#
# The installed `gaitgen` finds its data relative to its own location (lib/io/src/data_dir.cpp),
# so a prefix can be moved and does not need the source tree. tests/packaging checks all of it.

include(CMakePackageConfigHelpers)

set(GAITGEN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gaitgen)
set(GAITGEN_DATA_DIR ${CMAKE_INSTALL_DATADIR}/gaitgen)

set(GAITGEN_EXPORTED_TARGETS gaitgen_core gaitgen_io gaitgen_robustness)
if(TARGET gaitgen_world)
  list(APPEND GAITGEN_EXPORTED_TARGETS gaitgen_world)
  set(GAITGEN_HAVE_WORLD ON)
else()
  set(GAITGEN_HAVE_WORLD OFF)
endif()

install(TARGETS ${GAITGEN_EXPORTED_TARGETS} EXPORT gaitgenTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS gaitgen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# Public headers, one tree per layer, and the generated version header.
set(GAITGEN_HEADER_DIRS lib/core/include lib/io/include lib/robustness/include)
if(GAITGEN_HAVE_WORLD)
  list(APPEND GAITGEN_HEADER_DIRS lib/world/include)
endif()
foreach(dir IN LISTS GAITGEN_HEADER_DIRS)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/gaitgen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    COMPONENT development FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${GAITGEN_GENERATED_INCLUDE_DIR}/gaitgen/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gaitgen COMPONENT development)

# Data the command and the world read at run time.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robustness/suites/ DESTINATION ${GAITGEN_DATA_DIR}/suites
  COMPONENT runtime FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${GAITGEN_DATA_DIR}/models COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
  DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

# The CMake package.
install(EXPORT gaitgenTargets NAMESPACE gaitgen:: FILE gaitgenTargets.cmake
  DESTINATION ${GAITGEN_CMAKE_DIR} COMPONENT development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gaitgenConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gaitgenConfig.cmake
  INSTALL_DESTINATION ${GAITGEN_CMAKE_DIR}
  PATH_VARS GAITGEN_DATA_DIR)
# Before 1.0 a minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gaitgenConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gaitgenConfig.cmake ${PROJECT_BINARY_DIR}/gaitgenConfigVersion.cmake
  DESTINATION ${GAITGEN_CMAKE_DIR} COMPONENT development)

# pkg-config: gaitgen.pc is the gait library and its JSON forms (gaitgen::core, gaitgen::io). The
# prefix is found from the .pc file's own folder, so a moved prefix keeps working.
file(RELATIVE_PATH GAITGEN_PC_TO_PREFIX
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" GAITGEN_PC_TO_PREFIX "${GAITGEN_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/gaitgen.pc.in ${PROJECT_BINARY_DIR}/gaitgen.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/gaitgen.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT development)
