cmake_minimum_required(VERSION 3.25)
project(g4motion VERSION 0.1.0 LANGUAGES CXX)

# g4motion builds on its own (the top-level project: everything on, as scripts/ use it) or inside a
# parent project through add_subdirectory (PROJECT_IS_TOP_LEVEL false): then only the library
# layers are built by default, and tests, benchmarks, the Python module, the command line, install
# rules and -Werror are off unless the parent turns them on. Installed, it is a CMake package:
#   find_package(g4motion 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE g4motion::fitting)   # or ::algebra, ::motion, ::io
# (cmake/G4motionInstall.cmake; tests/consumer/ is such a consumer, run by CTest).

# C++20 for the targets of this tree. Consumers do not depend on this: every layer carries
# cxx_std_20 as a PUBLIC/INTERFACE compile feature (cmake/G4motionWarnings.cmake).
if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 20)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT DEFINED CMAKE_CXX_EXTENSIONS)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static layers also link into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(G4MOTION_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(G4MOTION_WARNINGS_AS_ERRORS "Compile g4motion's own code with -Werror" ${PROJECT_IS_TOP_LEVEL})
option(G4MOTION_BUILD_FITTING "Build g4motion::fitting (needs Ceres) and what is built on it" ON)
option(G4MOTION_BUILD_IO "Build g4motion::io (needs fitting and nlohmann_json)" ON)
option(G4MOTION_BUILD_CLI "Build the g4motion command line and g4motion::experiments (needs io, CLI11, fmt)"
       ${PROJECT_IS_TOP_LEVEL})
option(G4MOTION_BUILD_TESTS "Build the test suite (needs every layer and the command line, GTest)"
       ${PROJECT_IS_TOP_LEVEL})
option(G4MOTION_BUILD_BENCHMARKS "Build the Google Benchmark binary (needs fitting)" ${PROJECT_IS_TOP_LEVEL})
option(G4MOTION_BUILD_PYTHON "Build the g4motion Python module (pybind11)" ${PROJECT_IS_TOP_LEVEL})
option(G4MOTION_INSTALL "Generate the install rules and the CMake package (lib/cmake/g4motion)"
       ${PROJECT_IS_TOP_LEVEL})

include(GNUInstallDirs)
include(cmake/G4motionWarnings.cmake)

# The libFuzzer targets of tests/fuzz/ (scripts/fuzz.sh): clang only. Like G4MOTION_SANITIZE the
# options are directory-scoped: every target of this tree gets ASan + UBSan and libFuzzer's
# coverage instrumentation (fuzzer-no-link); tests/fuzz links its fuzz_TARGET executables with
# -fsanitize=fuzzer (libFuzzer's main).
option(G4MOTION_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan + UBSan)" OFF)
if(G4MOTION_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "g4motion: G4MOTION_FUZZ needs clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}; configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-14 (Debian: clang-14, libclang-rt-14-dev) or "
                        "use scripts/fuzz.sh")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies -------------------------------------------------------------------------------
# Every dependency comes from a Debian package (scripts/install-deps.sh); nothing is downloaded.
# Each package is looked for only when a part that needs it is built:
#   algebra, motion         Eigen 3.4, Boost (headers: laurent.hpp)
#   fitting                 + Ceres 2.1 (ceres_fit.hpp includes ceres/manifold.h)
#   io                      + nlohmann_json 3 (public headers), fmt (private)
#   command line (CLI)      + CLI11, fmt;   tests + GTest;   benchmarks + benchmark
# At top level a missing package is a configuration error. As a subproject a missing Ceres or
# nlohmann_json turns fitting or io (and what is built on it) off with a message, so that a parent
# needing only algebra/motion needs only Eigen and Boost; what the parent turns on explicitly
# (command line, tests, benchmarks, Python) is required.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

# g4motion_find_for(PART PACKAGE [find_package arguments...]): find PACKAGE for the part
# G4MOTION_BUILD_<PART>; required at top level, otherwise the part is turned off when it is missing.
macro(g4motion_find_for part package)
  if(G4MOTION_BUILD_${part})
    if(PROJECT_IS_TOP_LEVEL)
      find_package(${package} ${ARGN} REQUIRED)
    else()
      find_package(${package} ${ARGN} QUIET)
      if(NOT ${package}_FOUND)
        message(STATUS "g4motion: ${package} not found: G4MOTION_BUILD_${part} is off")
        set(G4MOTION_BUILD_${part} OFF)  # shadows the cache option in this directory
      endif()
    endif()
  endif()
endmacro()

g4motion_find_for(FITTING Ceres 2.1)
if(G4MOTION_BUILD_IO AND NOT G4MOTION_BUILD_FITTING)
  message(STATUS "g4motion: io needs fitting: G4MOTION_BUILD_IO is off")
  set(G4MOTION_BUILD_IO OFF)
endif()
g4motion_find_for(IO nlohmann_json 3)
g4motion_find_for(IO fmt)

foreach(_part CLI TESTS PYTHON)
  if(G4MOTION_BUILD_${_part} AND NOT G4MOTION_BUILD_IO)
    message(FATAL_ERROR "g4motion: G4MOTION_BUILD_${_part} needs g4motion::io (fitting: Ceres; io: "
                        "nlohmann_json, fmt); turn it off or provide them")
  endif()
endforeach()
if(G4MOTION_BUILD_TESTS AND NOT G4MOTION_BUILD_CLI)
  message(FATAL_ERROR "g4motion: the test suite (G4MOTION_BUILD_TESTS) needs the command line "
                      "(G4MOTION_BUILD_CLI)")
endif()
if(G4MOTION_BUILD_BENCHMARKS AND NOT G4MOTION_BUILD_FITTING)
  message(FATAL_ERROR "g4motion: the benchmarks (G4MOTION_BUILD_BENCHMARKS) need g4motion::fitting (Ceres)")
endif()
if(G4MOTION_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  find_package(fmt REQUIRED)
endif()

# ---- the layers, the experiments and the command line -------------------------------------------
add_subdirectory(algebra)
add_subdirectory(motion)
if(G4MOTION_BUILD_FITTING)
  add_subdirectory(fitting)
endif()
if(G4MOTION_BUILD_IO)
  add_subdirectory(calc)
  add_subdirectory(io)
  add_subdirectory(app)
endif()
if(G4MOTION_BUILD_CLI OR G4MOTION_BUILD_BENCHMARKS)
  add_subdirectory(experiments)
endif()

if(G4MOTION_INSTALL)
  include(cmake/G4motionInstall.cmake)
endif()

if(G4MOTION_BUILD_TESTS)
  enable_testing()
endif()

# The Python module (python/): pybind11 bindings over the library layers and io (before tests/,
# whose consumer test imports the installed module when it is built).
if(G4MOTION_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(G4MOTION_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz targets without the test suite (scripts/fuzz.sh); with it, tests/ adds them.
if(G4MOTION_FUZZ AND NOT G4MOTION_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
