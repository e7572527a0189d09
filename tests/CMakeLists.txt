include(GoogleTest)
# One test executable per layer: tests/<layer>/*.cpp, linked with that layer only, plus the shared
# helpers of tests/support/ (random poses over any scalar, tolerances).
# (Ceres is linked everywhere for ceres/jet.h, used to test the scalar-generic code with Jets.)
set(_lib_algebra g4motion::algebra Ceres::ceres)
set(_lib_motion g4motion::motion Ceres::ceres)
set(_lib_fitting g4motion::fitting)
# (the io suite also runs solve() on its specs: app, the service above io.)
set(_lib_io g4motion::io g4motion::app fmt::fmt)
set(_lib_calc g4motion::calc)  # the calc language alone: no fitting, no Ceres
set(_lib_experiments g4motion::experiments)
set(_lib_cli g4motion_cli)
# The suites whose meaning depends on the run-time kernels run once per G4MOTION_ISA value (on a
# processor without a wider instruction set the limit changes nothing, and the run repeats).
set(_isa_layers algebra motion)
set(_isa_values generic avx2 avx512)
# The environment of the discovered tests. gtest_discover_tests re-splits a list-valued property
# into separate words (an ENVIRONMENT "A=1;B=2" sets A only and a property named "B=2"), so each
# property carries one value: the source tree through ENVIRONMENT_MODIFICATION, the command line's
# path or the kernel cap through ENVIRONMENT.
set(_source_env "G4MOTION_SOURCE_DIR=set:${PROJECT_SOURCE_DIR}")
set(_bin_env "G4MOTION_BIN=${PROJECT_BINARY_DIR}/experiments/g4motion")
foreach(layer algebra motion fitting calc io experiments cli)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(NOT _srcs)
    continue()
  endif()
  add_executable(test_${layer} ${_srcs})
  target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${layer} PRIVATE ${_lib_${layer}} GTest::gtest_main)
  if(layer IN_LIST _isa_layers)
    foreach(isa ${_isa_values})
      gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 120 TEST_SUFFIX ".isa_${isa}"
        PROPERTIES ENVIRONMENT "G4MOTION_ISA=${isa}" ENVIRONMENT_MODIFICATION "${_source_env}")
    endforeach()
  else()
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT "${_bin_env}"
      ENVIRONMENT_MODIFICATION "${_source_env}")
  endif()
  if(layer STREQUAL "cli")
    add_dependencies(test_${layer} g4motion)
  endif()
endforeach()

# The Slurm job array of scripts/slurm/compare_array.sh, on a single-node Slurm that the test starts
# and stops under its own directory of this build tree (tests/slurm/, label "slurm"): skipped (77)
# where slurm-wlm or munge is missing or cannot start. Ports are asked of the kernel at run time, so
# the Release and the sanitizer build (or two clones) can run it at once. PROCESSORS 2: the node
# offers both cores to the array.
if(TARGET g4motion)
  add_test(NAME slurm_compare_array
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_array_test.sh $<TARGET_FILE:g4motion>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
  set_tests_properties(slurm_compare_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300
    PROCESSORS 2)
endif()

# The fuzz targets' replay tests (tests/fuzz/, label "fuzz"): each target's code run on its whole
# corpus tests/fuzz/corpus/TARGET with this build's compiler.
add_subdirectory(fuzz)

# The consumer tests (tests/consumer/, label "consumer"): a small project that uses g4motion the way
# a user's would, once through the installed package (find_package, after `cmake --install` of this
# build into a scratch prefix) and once through add_subdirectory of the source tree; each checks its
# compile line (C++20 from the targets, none of the project's -Werror/-Wpedantic/sanitizer options)
# and its output. Release builds only, not with G4MOTION_SANITIZE (CI time); same generator,
# compiler and launcher as this build. PROCESSORS 2: each builds with -j2, so under `ctest -j2` it
# runs alone; the add_subdirectory one compiles algebra and fitting again (cold: ~2 min of CPU).
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT G4MOTION_SANITIZE AND G4MOTION_INSTALL)
  # With the Python module, the find_package run also imports it from the installed prefix.
  set(_python_args "")
  if(TARGET g4motion_python)
    set(_python_args -DPYTHON_EXECUTABLE=${Python3_EXECUTABLE} -DPYTHON_INSTALL_DIR=${G4MOTION_PYTHON_INSTALL_DIR})
  endif()
  foreach(mode find_package add_subdirectory)
    add_test(NAME consumer_${mode}
      COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DG4MOTION_BINARY_DIR=${PROJECT_BINARY_DIR}
              -DG4MOTION_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode}
              -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
              -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}" ${_python_args}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
    set_tests_properties(consumer_${mode} PROPERTIES LABELS consumer TIMEOUT 900 PROCESSORS 2)
  endforeach()
  # The installed package used from clang-14 (the vector kernels compiled by clang too), when the
  # build itself is not clang's.
  find_program(G4MOTION_CLANG14 clang++-14)
  if(G4MOTION_CLANG14 AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_test(NAME consumer_find_package_clang
      COMMAND ${CMAKE_COMMAND} -DMODE=find_package -DG4MOTION_BINARY_DIR=${PROJECT_BINARY_DIR}
              -DG4MOTION_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_clang
              -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
              -DCXX_COMPILER=${G4MOTION_CLANG14} "-DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
    set_tests_properties(consumer_find_package_clang PROPERTIES LABELS consumer TIMEOUT 900 PROCESSORS 2)
  endif()
endif()

# Every repository path that README.md, python/README.md and docs/ name exists
# (scripts/check_docs_paths.py).
find_program(G4MOTION_PYTHON3 python3)
if(G4MOTION_PYTHON3)
  add_test(NAME docs_paths
    COMMAND ${G4MOTION_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_docs_paths.py)
  set_tests_properties(docs_paths PROPERTIES LABELS docs)
endif()
