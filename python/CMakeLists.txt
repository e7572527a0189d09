# The g4motion Python module (issue 9): a pybind11 extension `g4motion._g4motion` (src/module.cpp)
# and the pure-Python package `g4motion` (g4motion/__init__.py) that re-exports it.
#
# In the build tree the package is assembled in ${CMAKE_CURRENT_BINARY_DIR} (this directory of the
# build): PYTHONPATH=<build>/python makes `import g4motion` work without installing.
#
# Skipped, with a message, when pybind11 or the Python development files are missing (unless
# G4MOTION_REQUIRE_PYTHON is ON, which makes that an error) and when G4MOTION_SANITIZE is ON: an
# ASan-instrumented extension cannot be loaded into an uninstrumented interpreter.

option(G4MOTION_REQUIRE_PYTHON "Fail the configuration when the Python module cannot be built" OFF)

if(G4MOTION_SANITIZE)
  message(STATUS "g4motion Python module: not built (G4MOTION_SANITIZE is ON; an ASan-instrumented "
                 "extension cannot be loaded into an uninstrumented python)")
  return()
endif()

macro(g4motion_python_unavailable reason)
  if(G4MOTION_REQUIRE_PYTHON)
    message(FATAL_ERROR "g4motion Python module: ${reason}")
  endif()
  message(STATUS "g4motion Python module: not built (${reason}; install pybind11-dev and "
                 "python3-dev, or configure with -DG4MOTION_BUILD_PYTHON=OFF to silence this)")
  return()
endmacro()

# The system interpreter by default (the one the Debian packages python3-numpy, python3-pytest
# and pybind11-dev go with), not whatever `python3` comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the g4motion module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  g4motion_python_unavailable("Python 3 interpreter or development files (python3-dev) not found")
endif()
# With Python3 found first, pybind11's config uses FindPython (pybind11NewTools).
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  g4motion_python_unavailable("pybind11 (CMake config) not found")
endif()
message(STATUS "g4motion Python module: pybind11 ${pybind11_VERSION}, ${Python3_EXECUTABLE} "
               "(Python ${Python3_VERSION})")

# The extension, put straight into the package directory of the build tree.
set(G4MOTION_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/g4motion)
# No link-time optimization (pybind11 adds -flto when CMAKE_INTERPROCEDURAL_OPTIMIZATION is
# undefined): the work is in the layers, which are not LTO objects, and a serial LTO link costs the
# test command (CI) a minute.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(g4motion_python MODULE src/module.cpp)
set_target_properties(g4motion_python PROPERTIES
  OUTPUT_NAME _g4motion
  LIBRARY_OUTPUT_DIRECTORY ${G4MOTION_PYTHON_PACKAGE_DIR})
target_link_libraries(g4motion_python PRIVATE g4motion::app g4motion::io g4motion::fitting g4motion::motion
                                              g4motion::algebra g4motion::options)
# The comparison methods of `g4motion compare` (issue 8) come from g4motion::experiments, which is
# built with the command line (G4MOTION_BUILD_CLI); without it the module has no methods(),
# method_motion() or compare() (g4motion.has_compare is False).
if(TARGET g4motion::experiments)
  target_link_libraries(g4motion_python PRIVATE g4motion::experiments)
  target_compile_definitions(g4motion_python PRIVATE G4MOTION_PYTHON_HAS_EXPERIMENTS)
  message(STATUS "g4motion Python module: with the comparison methods (g4motion::experiments)")
else()
  message(STATUS "g4motion Python module: without the comparison methods (g4motion::experiments "
                 "is built only with G4MOTION_BUILD_CLI)")
endif()
# pybind11 and Python headers as system headers: their warnings are not ours (-Werror).
get_target_property(_pybind11_includes pybind11::headers INTERFACE_INCLUDE_DIRECTORIES)
if(_pybind11_includes)
  target_include_directories(g4motion_python SYSTEM PRIVATE ${_pybind11_includes})
endif()
target_include_directories(g4motion_python SYSTEM PRIVATE ${Python3_INCLUDE_DIRS})

# The pure-Python part of the package, copied next to the extension at build time.
set(G4MOTION_PYTHON_SOURCES g4motion/__init__.py)
set(_copied)
foreach(_py IN LISTS G4MOTION_PYTHON_SOURCES)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${_py}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${_py}
            ${CMAKE_CURRENT_BINARY_DIR}/${_py}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_py}
    COMMENT "g4motion Python package: ${_py}")
  list(APPEND _copied ${CMAKE_CURRENT_BINARY_DIR}/${_py})
endforeach()
add_custom_target(g4motion_python_package ALL DEPENDS ${_copied})
add_dependencies(g4motion_python g4motion_python_package)

# ---- install -----------------------------------------------------------------------------------
# G4MOTION_PYTHON_INSTALL_DIR is relative to CMAKE_INSTALL_PREFIX (or absolute). Default: the
# Debian layout when the interpreter is a Debian one (its sys.path has .../python3/dist-packages):
# lib/python3/dist-packages for the prefix /usr, lib/python3.X/dist-packages otherwise (both on
# Debian's sys.path); elsewhere the prefix-relative `platlib` of sysconfig's posix_prefix scheme
# (lib/python3.X/site-packages).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sys, sysconfig; debian = any(p.endswith('/python3/dist-packages') for p in sys.path); v = '%d.%d' % sys.version_info[:2]; print('debian' if debian else 'other'); print(v); print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'))"
  OUTPUT_VARIABLE _py_layout OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _py_layout_rc)
set(_py_default_dir "lib/python3/dist-packages")
if(_py_layout_rc EQUAL 0)
  string(REPLACE "\n" ";" _py_layout "${_py_layout}")
  list(GET _py_layout 0 _py_kind)
  list(GET _py_layout 1 _py_version)
  list(GET _py_layout 2 _py_platlib)
  if(_py_kind STREQUAL "debian")
    if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
      set(_py_default_dir "lib/python3/dist-packages")
    else()
      set(_py_default_dir "lib/python${_py_version}/dist-packages")
    endif()
  else()
    set(_py_default_dir "${_py_platlib}")
  endif()
endif()
set(G4MOTION_PYTHON_INSTALL_DIR "${_py_default_dir}" CACHE STRING
    "Where `cmake --install` puts the g4motion Python package (relative to the prefix, or absolute)")
install(TARGETS g4motion_python LIBRARY DESTINATION ${G4MOTION_PYTHON_INSTALL_DIR}/g4motion
        COMPONENT python)
install(FILES ${G4MOTION_PYTHON_SOURCES} DESTINATION ${G4MOTION_PYTHON_INSTALL_DIR}/g4motion
        COMPONENT python)

# ---- tests -------------------------------------------------------------------------------------
# pytest over python/tests against the package in the build tree (needs python3-pytest and
# python3-numpy for the interpreter above).
if(G4MOTION_BUILD_TESTS AND (NOT DEFINED BUILD_TESTING OR BUILD_TESTING))
  add_test(NAME python_bindings
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_bindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};G4MOTION_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    LABELS python)
  # The worked example (experiments/python/example1.py) runs and writes its plot: it solves the
  # paper's example 1, checks the end constraints (assertions) and saves the speed profile.
  add_test(NAME python_example1
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} PYTHONDONTWRITEBYTECODE=1
                   ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/experiments/python/example1.py
                   ${CMAKE_CURRENT_BINARY_DIR}/example1_speeds.png)
  set_tests_properties(python_example1 PROPERTIES LABELS python PASS_REGULAR_EXPRESSION "wrote .*example1_speeds\\.png")
endif()
