# A project that uses g4motion the way a user's would (run by tests/consumer/run_consumer.cmake,
# CTest label "consumer"): either the installed package or the source tree as a subdirectory.
#   cmake -S tests/consumer -B B -DG4MOTION_CONSUMER_MODE=find_package -DCMAKE_PREFIX_PATH=<prefix>
#   cmake -S tests/consumer -B B -DG4MOTION_CONSUMER_MODE=add_subdirectory -DG4MOTION_SOURCE_TREE=<src>
# Deliberately no CMAKE_CXX_STANDARD: C++20 must come with the g4motion targets (cxx_std_20).
# Its own warnings are -Wall -Wextra without -Werror; nothing of g4motion's own options
# (-Wpedantic, -Werror, sanitizers) may reach its compile line — run_consumer.cmake checks.
cmake_minimum_required(VERSION 3.25)
project(g4motion_consumer LANGUAGES CXX)

set(G4MOTION_CONSUMER_MODE "find_package" CACHE STRING "How to get g4motion: find_package or add_subdirectory")
set_property(CACHE G4MOTION_CONSUMER_MODE PROPERTY STRINGS find_package add_subdirectory)
set(G4MOTION_SOURCE_TREE "" CACHE PATH "The g4motion source tree (add_subdirectory mode)")

if(G4MOTION_CONSUMER_MODE STREQUAL "find_package")
  find_package(g4motion 0.1 REQUIRED)
elseif(G4MOTION_CONSUMER_MODE STREQUAL "add_subdirectory")
  if(NOT EXISTS "${G4MOTION_SOURCE_TREE}/CMakeLists.txt")
    message(FATAL_ERROR "G4MOTION_SOURCE_TREE must name the g4motion source tree (got '${G4MOTION_SOURCE_TREE}')")
  endif()
  add_subdirectory(${G4MOTION_SOURCE_TREE} g4motion)
else()
  message(FATAL_ERROR "G4MOTION_CONSUMER_MODE must be find_package or add_subdirectory "
                      "(got '${G4MOTION_CONSUMER_MODE}')")
endif()

add_executable(g4motion_consumer main.cpp)
target_compile_options(g4motion_consumer PRIVATE -Wall -Wextra)
target_link_libraries(g4motion_consumer PRIVATE g4motion::fitting)

# The calc language alone: g4motion::calc needs the algebra only, not fitting or Ceres.
add_executable(g4motion_calc_consumer calc_main.cpp)
target_compile_options(g4motion_calc_consumer PRIVATE -Wall -Wextra)
target_link_libraries(g4motion_calc_consumer PRIVATE g4motion::calc)
