# g4motion::experiments — the experiments as library functions (the paper's reproduction, the
# demonstration), testable and callable without the command line: experiments/src/*.cpp with public
# headers under experiments/include/g4motion/experiments/.
# Built with the command line (G4MOTION_BUILD_CLI); neither is exported as a package target, the
# g4motion executable is installed (bin/).
if(G4MOTION_BUILD_CLI)
  file(GLOB _experiments_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(_experiments_srcs)
    add_library(g4motion_experiments STATIC ${_experiments_srcs})
    target_include_directories(g4motion_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(g4motion_experiments PUBLIC g4motion::app PRIVATE fmt::fmt)
    # Where the figures scripts are found from any working directory (find_script): installed
    # beside the executable (share/g4motion/scripts) or in the source tree it was built from.
    target_compile_definitions(g4motion_experiments PRIVATE
      "G4MOTION_BUILT_FROM_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\""
      "G4MOTION_INSTALLED_SCRIPTS_DIR=\"${CMAKE_INSTALL_DATADIR}/g4motion/scripts\""
      "G4MOTION_INSTALLED_BIN_DIR=\"${CMAKE_INSTALL_BINDIR}\"")
    # The version recorded in the run.json of each comparison (compare_shards.hpp).
    set_source_files_properties(src/compare_merge.cpp PROPERTIES
      COMPILE_DEFINITIONS "G4MOTION_VERSION=\"${PROJECT_VERSION}\"")
    add_library(g4motion::experiments ALIAS g4motion_experiments)
  endif()

  # The g4motion command line: one thin subcommand per file in cli/ (parse, call the library, map
  # errors to exit statuses).
  file(GLOB _cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
  add_library(g4motion_cli STATIC ${_cli_srcs})
  target_include_directories(g4motion_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(g4motion_cli PUBLIC g4motion::app nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
  if(TARGET g4motion_experiments)
    target_link_libraries(g4motion_cli PUBLIC g4motion::experiments)
  endif()

  add_executable(g4motion main.cpp)
  target_link_libraries(g4motion PRIVATE g4motion_cli)
  if(G4MOTION_INSTALL)
    install(TARGETS g4motion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(FILES ${PROJECT_SOURCE_DIR}/scripts/figures.py ${PROJECT_SOURCE_DIR}/scripts/compare_figures.py
            DESTINATION ${CMAKE_INSTALL_DATADIR}/g4motion/scripts)
  endif()
endif()

# Google Benchmark over the library layers (fitting and below); not installed.
if(G4MOTION_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(NOT TARGET g4motion_io)  # io_bench.cpp times the io layer's sampler
    list(FILTER _bench_srcs EXCLUDE REGEX "/io_bench\\.cpp$")
  endif()
  add_executable(g4motion_bench ${_bench_srcs})
  target_link_libraries(g4motion_bench PRIVATE g4motion::fitting benchmark::benchmark_main)
  if(TARGET g4motion_io)
    target_link_libraries(g4motion_bench PRIVATE g4motion::io)
  endif()
endif()
