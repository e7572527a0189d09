# The g4motion command line: one subcommand per file in cli/.
file(GLOB _cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_library(g4motion_cli STATIC ${_cli_srcs})
target_include_directories(g4motion_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(g4motion_cli PUBLIC g4motion::fitting nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)

add_executable(g4motion main.cpp)
target_link_libraries(g4motion PRIVATE g4motion_cli)

if(G4MOTION_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(g4motion_bench ${_bench_srcs})
  target_link_libraries(g4motion_bench PRIVATE g4motion::fitting benchmark::benchmark_main)
endif()
