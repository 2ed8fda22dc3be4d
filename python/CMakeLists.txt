# The Python package `gaitgen`: a compiled extension (pybind11) beside pure-Python modules,
# assembled in <build>/python/gaitgen/ so that PYTHONPATH=<build>/python finds it, and installed
# into the interpreter's package folder under the prefix. Built only when pybind11 is found.

# The Debian packages the module and its tests use (python3-numpy, -pytest, -matplotlib) belong
# to the system interpreter; a python3 earlier on PATH (pyenv, a venv) may lack them. Prefer the
# system one unless the user names another with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  message(STATUS "gaitgen: Python development files not found; the Python module is not built")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "gaitgen: pybind11 not found (Debian: pybind11-dev); the Python module is not built")
  return()
endif()
if(NOT TARGET gaitgen::world)
  message(STATUS "gaitgen: the Python module needs the world (GAITGEN_BUILD_WORLD=ON); not built")
  return()
endif()
message(STATUS "gaitgen: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")

# A shared module can only link position-independent code. The libraries are static; they are
# compiled as PIC with -fno-semantic-interposition, which keeps the code the executables get the
# same as the default PIE build (calls inside a library stay direct and inlinable).
foreach(lib gaitgen_core gaitgen_io gaitgen_world)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
endforeach()

set(GAITGEN_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/gaitgen)
# NO_EXTRAS: no link-time optimisation (GCC warns about its serial LTRANS jobs; the hot loops are
# in the libraries, compiled as everywhere else) and no stripping.
pybind11_add_module(gaitgen_python MODULE NO_EXTRAS src/module.cpp ${PROJECT_SOURCE_DIR}/app/options.cpp)
set_target_properties(gaitgen_python PROPERTIES
  OUTPUT_NAME _gaitgen
  LIBRARY_OUTPUT_DIRECTORY ${GAITGEN_PYTHON_PACKAGE_DIR})
# The command line's own parsers (app/options.cpp) check the module's input, so Python raises the
# CLI's messages.
target_include_directories(gaitgen_python PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_compile_definitions(gaitgen_python PRIVATE GAITGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(gaitgen_python PRIVATE gaitgen::core gaitgen::io gaitgen::world CLI11::CLI11 fmt::fmt gaitgen_warnings)

# The pure-Python half, copied beside the extension (configure_file reruns when a file changes).
set(GAITGEN_PYTHON_SOURCES __init__.py env.py robustness.py _paths.py)
foreach(f IN LISTS GAITGEN_PYTHON_SOURCES)
  configure_file(gaitgen/${f} ${GAITGEN_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the prefix: where the interpreter looks
# under that prefix. Debian's python3 searches /usr/lib/python3/dist-packages and
# /usr/local/lib/python3.X/dist-packages; other builds <prefix>/lib/python3.X/site-packages. For
# any other prefix set PYTHONPATH to <prefix>/<this folder>.
if(NOT DEFINED GAITGEN_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c [=[
import sys, sysconfig
debian = 'deb_system' in sysconfig.get_scheme_names()
if debian and sys.argv[1] == '/usr':
    print('lib/python3/dist-packages')
elif debian:
    print('lib/python%d.%d/dist-packages' % sys.version_info[:2])
else:
    print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))
]=] ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE GAITGEN_PYTHON_PLATLIB OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(GAITGEN_PYTHON_INSTALL_DIR ${GAITGEN_PYTHON_PLATLIB} CACHE STRING
    "Folder under the install prefix for the Python package gaitgen")
endif()
install(TARGETS gaitgen_python LIBRARY DESTINATION ${GAITGEN_PYTHON_INSTALL_DIR}/gaitgen COMPONENT runtime)
foreach(f IN LISTS GAITGEN_PYTHON_SOURCES)
  install(FILES gaitgen/${f} DESTINATION ${GAITGEN_PYTHON_INSTALL_DIR}/gaitgen COMPONENT runtime)
endforeach()

# pytest's suite (ci/test runs it with this interpreter); the figures test is labelled apart.
set(GAITGEN_PYTHON ${Python_EXECUTABLE} CACHE INTERNAL "The interpreter the Python module was built for")
