# The fuzz targets (docs/fuzzing.md): one libFuzzer entry point (LLVMFuzzerTestOneInput) per input
# reader, tests/fuzz/TARGET.cpp, built two ways:
#   • G4MOTION_FUZZ (clang only; top-level CMakeLists.txt compiles the whole tree with
#     -fsanitize=fuzzer-no-link,address,undefined): fuzz_TARGET, linked with libFuzzer's main
#     (-fsanitize=fuzzer). scripts/fuzz.sh TARGET SECONDS builds and runs one.
#   • G4MOTION_BUILD_TESTS (any compiler): fuzz_replay_TARGET, the same code with the replay main
#     (replay_main.cpp), and the CTest test fuzz_replay_TARGET (label "fuzz") that runs it on every
#     file of tests/fuzz/corpus/TARGET — the seeds and every input that ever found a bug.
# The comparison readers (compare_spec, results_csv) need g4motion::experiments (the command line
# build, G4MOTION_BUILD_CLI).
set(_fuzz_targets spec_solve motion_sample calc)
set(_fuzz_libs_spec_solve g4motion::app)
set(_fuzz_libs_motion_sample g4motion::io)
set(_fuzz_libs_calc g4motion::calc)
if(TARGET g4motion_experiments)
  list(APPEND _fuzz_targets compare_spec results_csv)
  set(_fuzz_libs_compare_spec g4motion::experiments)
  set(_fuzz_libs_results_csv g4motion::experiments)
endif()

foreach(target ${_fuzz_targets})
  if(G4MOTION_FUZZ)
    add_executable(fuzz_${target} ${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${_fuzz_libs_${target}})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
  if(G4MOTION_BUILD_TESTS)
    add_executable(fuzz_replay_${target} ${target}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${target} PRIVATE ${_fuzz_libs_${target}})
    add_test(NAME fuzz_replay_${target}
             COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS fuzz TIMEOUT 600)
  endif()
endforeach()
