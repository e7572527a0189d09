# The consumer test (CTest label "consumer"; tests/CMakeLists.txt): builds and runs the project in
# this directory against a g4motion build, the way a user would, and checks what it printed.
#   cmake -DMODE=find_package|add_subdirectory -DG4MOTION_BINARY_DIR=<build> -DG4MOTION_SOURCE_DIR=<src>
#         -DWORK_DIR=<scratch> -DGENERATOR=<gen> -DMAKE_PROGRAM=<ninja> -DCXX_COMPILER=<c++>
#         [-DCXX_LAUNCHER=<ccache>] -P run_consumer.cmake
# find_package: `cmake --install <build> --prefix WORK_DIR/prefix`, checks the installed layout, and
#   the consumer finds g4motion there through CMAKE_PREFIX_PATH (and nowhere else).
# add_subdirectory: the consumer adds the source tree; only its own target is built (-j2), which
#   compiles the layers it needs (algebra, fitting) again.
# Both: the consumer's own compile line has -Wall -Wextra and C++20 (from cxx_std_20: the consumer
# sets no standard) and none of g4motion's own options (-Werror, -Wpedantic, -fsanitize); it runs,
# checks its constraints to 1e-9 (exit status) and prints the instruction set; with G4MOTION_ISA=
# generic it must print "generic".
cmake_minimum_required(VERSION 3.25)

foreach(v MODE G4MOTION_BINARY_DIR G4MOTION_SOURCE_DIR WORK_DIR GENERATOR MAKE_PROGRAM CXX_COMPILER)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${v}=... is required")
  endif()
endforeach()

# run(<what> COMMAND...): execute, echo the output, fail with it on a non-zero status.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): ${what} failed (${rc}):\n${out}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(src ${G4MOTION_SOURCE_DIR}/tests/consumer)
set(build ${WORK_DIR}/build)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

set(configure_args -S ${src} -B ${build} -G ${GENERATOR} -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
    -DG4MOTION_CONSUMER_MODE=${MODE})
if(DEFINED CXX_LAUNCHER AND NOT CXX_LAUNCHER STREQUAL "")
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()

if(MODE STREQUAL "find_package")
  run("cmake --install" ${CMAKE_COMMAND} --install ${G4MOTION_BINARY_DIR} --prefix ${prefix})
  # Includes libdir as GNUInstallDirs chose it for a non-/usr prefix.
  foreach(f include/g4motion/algebra/pose.hpp include/g4motion/algebra/detail/kernels/target.hpp
            include/g4motion/motion/bspline.hpp include/g4motion/fitting/interpolation.hpp
            include/g4motion/io/json.hpp include/g4motion/io/calc.hpp include/g4motion/app/solve.hpp
            lib/libg4motion_algebra.a lib/libg4motion_fitting.a lib/libg4motion_calc.a lib/libg4motion_app.a
            lib/cmake/g4motion/g4motionConfig.cmake lib/cmake/g4motion/g4motionConfigVersion.cmake
            lib/cmake/g4motion/g4motionTargets.cmake bin/g4motion)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "consumer (find_package): ${f} was not installed into ${prefix}")
    endif()
  endforeach()
  list(APPEND configure_args -DCMAKE_PREFIX_PATH=${prefix})
  set(target all)
  # The Python module, when the build has it (-DPYTHON_EXECUTABLE, -DPYTHON_INSTALL_DIR relative to
  # the prefix): it imports from the installed prefix, alone on PYTHONPATH, and computes (the code
  # is one line per statement: a ';' would split the CMake argument).
  if(DEFINED PYTHON_EXECUTABLE AND NOT PYTHON_EXECUTABLE STREQUAL "")
    if(IS_ABSOLUTE "${PYTHON_INSTALL_DIR}")
      message(FATAL_ERROR "consumer (find_package): PYTHON_INSTALL_DIR must be relative to the prefix")
    endif()
    set(site ${prefix}/${PYTHON_INSTALL_DIR})
    if(NOT EXISTS ${site}/g4motion/__init__.py)
      message(FATAL_ERROR "consumer (find_package): the Python package was not installed into ${site}")
    endif()
    run("import g4motion from the prefix" ${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON_EXECUTABLE}
        -c "import os, sys, g4motion as g
f = os.path.realpath(g.__file__)
assert f.startswith(os.path.realpath(sys.argv[1])), f
p = g.Pose.translation([1, 2, 3]).transform([[0.0, 0.0, 0.0]])
assert abs(p - [[1, 2, 3]]).max() < 1e-15, p
print('python: OK', f)"
        ${site})
    if(NOT run_output MATCHES "python: OK")
      message(FATAL_ERROR "consumer (find_package): the installed Python module:\n${run_output}")
    endif()
    message(STATUS "${run_output}")
  endif()
elseif(MODE STREQUAL "add_subdirectory")
  list(APPEND configure_args -DG4MOTION_SOURCE_TREE=${G4MOTION_SOURCE_DIR})
  set(target g4motion_consumer g4motion_calc_consumer)
else()
  message(FATAL_ERROR "run_consumer.cmake: MODE must be find_package or add_subdirectory (got '${MODE}')")
endif()

run("configure" ${CMAKE_COMMAND} ${configure_args})
if(MODE STREQUAL "find_package")
  # The package found must be the one just installed.
  file(STRINGS ${build}/CMakeCache.txt dir_line REGEX "^g4motion_DIR:")
  if(NOT dir_line STREQUAL "g4motion_DIR:PATH=${prefix}/lib/cmake/g4motion")
    message(FATAL_ERROR "consumer (find_package): found g4motion elsewhere: ${dir_line}")
  endif()
endif()
run("build" ${CMAKE_COMMAND} --build ${build} --target ${target} -j 2)

# The calc-only consumer links no Ceres: neither its link command (Ninja) nor the shared libraries
# it loads name it.
if(GENERATOR STREQUAL "Ninja")
  run("the calc consumer's link command" ${MAKE_PROGRAM} -C ${build} -t commands g4motion_calc_consumer)
  string(REGEX MATCH "[^\n]*-o g4motion_calc_consumer[^\n]*" link_line "${run_output}")
  if(link_line STREQUAL "")
    message(FATAL_ERROR "consumer (${MODE}): no link command for g4motion_calc_consumer:\n${run_output}")
  endif()
  if(link_line MATCHES "ceres|g4motion_fitting|g4motion_io")
    message(FATAL_ERROR "consumer (${MODE}): g4motion::calc links more than the algebra: ${link_line}")
  endif()
  message(STATUS "calc consumer link command: ${link_line}")
endif()
find_program(LDD ldd)
if(LDD)
  run("ldd of the calc consumer" ${LDD} ${build}/g4motion_calc_consumer)
  if(run_output MATCHES "ceres")
    message(FATAL_ERROR "consumer (${MODE}): the calc consumer loads Ceres:\n${run_output}")
  endif()
endif()
run("run the calc consumer" ${build}/g4motion_calc_consumer)
if(NOT run_output MATCHES "calc consumer: OK\n")
  message(FATAL_ERROR "consumer (${MODE}): the calc consumer:\n${run_output}")
endif()

# The consumer's own compile command.
file(READ ${build}/compile_commands.json commands)
string(JSON n LENGTH "${commands}")
set(command "")
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON file GET "${commands}" ${i} file)
  if(file MATCHES "tests/consumer/main\\.cpp$")
    string(JSON command GET "${commands}" ${i} command)
  endif()
endforeach()
if(command STREQUAL "")
  message(FATAL_ERROR "consumer (${MODE}): main.cpp not in ${build}/compile_commands.json")
endif()
message(STATUS "consumer compile command: ${command}")
foreach(required -Wall -Wextra)
  if(NOT command MATCHES "(^| )${required}( |$)")
    message(FATAL_ERROR "consumer (${MODE}): ${required} missing from its compile command")
  endif()
endforeach()
if(NOT command MATCHES "(^| )-std=(c|gnu)\\+\\+20( |$)")
  message(FATAL_ERROR "consumer (${MODE}): no -std=c++20/gnu++20 (cxx_std_20 did not travel)")
endif()
foreach(forbidden -Werror -Wpedantic -fsanitize)
  if(command MATCHES "(^| )${forbidden}")
    message(FATAL_ERROR "consumer (${MODE}): g4motion's own option ${forbidden} reached the consumer")
  endif()
endforeach()

# Run it: its exit status says whether the constraints were met; check the printed lines.
run("run" ${CMAKE_COMMAND} -E env --unset=G4MOTION_ISA ${build}/g4motion_consumer)
message(STATUS "consumer output:\n${run_output}")
foreach(line "instruction set: (generic|avx2_fma|avx512)\n" "degree [0-9]+, 7 control poses, domain \\[0, 3\\]\n"
             "t = 1\\.5: S = " "consumer: OK\n")
  if(NOT run_output MATCHES "${line}")
    message(FATAL_ERROR "consumer (${MODE}): output lacks '${line}':\n${run_output}")
  endif()
endforeach()
# The consumer's compiler built the vector kernels (they live in g4motion's headers), and on a
# processor with AVX2 the run-time choice is a vector kernel, not the generic product: a compiler
# that silently compiled only the generic code (clang did, before the kernels were made portable)
# fails here.
if(NOT run_output MATCHES "compiled kernels: up to avx512")
  message(FATAL_ERROR "consumer (${MODE}, ${CXX_COMPILER}): the vector kernels were not compiled:\n${run_output}")
endif()
if(EXISTS /proc/cpuinfo)
  file(STRINGS /proc/cpuinfo cpu_flags REGEX "^flags" LIMIT_COUNT 1)
  if(cpu_flags MATCHES " avx2( |$)" AND cpu_flags MATCHES " fma( |$)"
     AND NOT run_output MATCHES "instruction set: (avx2_fma|avx512)\n")
    message(FATAL_ERROR "consumer (${MODE}, ${CXX_COMPILER}): the processor has AVX2 but the generic "
                        "kernel was chosen:\n${run_output}")
  endif()
endif()
run("run with G4MOTION_ISA=generic" ${CMAKE_COMMAND} -E env G4MOTION_ISA=generic ${build}/g4motion_consumer)
if(NOT run_output MATCHES "instruction set: generic\n" OR NOT run_output MATCHES "consumer: OK\n")
  message(FATAL_ERROR "consumer (${MODE}): with G4MOTION_ISA=generic:\n${run_output}")
endif()
message(STATUS "consumer (${MODE}): OK")
