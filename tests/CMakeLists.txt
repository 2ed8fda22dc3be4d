# One test folder per layer; each registers its tests with gtest_discover_tests.
add_subdirectory(core)
foreach(dir world robustness cli ci)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
