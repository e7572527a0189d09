# The project's own compile options: -Wall -Wextra -Wpedantic, warnings as errors
# (G4MOTION_WARNINGS_AS_ERRORS, on at top level) and an optional ASan/UBSan configuration
# (G4MOTION_SANITIZE).
#
# They are directory-scoped (add_compile_options / add_link_options in the top-level directory), so
# they apply to every target defined in this source tree — the layers, experiments, the command
# line, tests, benchmarks, the Python module — and to nothing a user of g4motion compiles: neither
# an installed package's consumer (the exported targets carry no options) nor a parent project that
# uses add_subdirectory(g4motion) (its directories are not below this one). Such a parent that
# turns G4MOTION_SANITIZE on must link its own executables with -fsanitize=address,undefined.
set(G4MOTION_COMPILE_OPTIONS -Wall -Wextra -Wpedantic)
if(G4MOTION_WARNINGS_AS_ERRORS)
  list(APPEND G4MOTION_COMPILE_OPTIONS -Werror)
endif()
set(G4MOTION_LINK_OPTIONS)
if(G4MOTION_SANITIZE)
  list(APPEND G4MOTION_COMPILE_OPTIONS
       -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  list(APPEND G4MOTION_LINK_OPTIONS -fsanitize=address,undefined)
endif()
add_compile_options(${G4MOTION_COMPILE_OPTIONS})
add_link_options(${G4MOTION_LINK_OPTIONS})

# g4motion::options: the same options as an INTERFACE target, for a target of this tree that wants
# to state them (linking it adds nothing new here: options are de-duplicated). Never installed or
# exported, and no layer links it.
add_library(g4motion_options INTERFACE)
add_library(g4motion::options ALIAS g4motion_options)
target_compile_options(g4motion_options INTERFACE ${G4MOTION_COMPILE_OPTIONS})
target_link_options(g4motion_options INTERFACE ${G4MOTION_LINK_OPTIONS})

# g4motion_layer(NAME DEPS...): a library target g4motion::NAME (EXPORT_NAME NAME; the build target
# is g4motion_NAME) with public headers under NAME/include/g4motion/NAME/, built from
# NAME/src/*.cpp — or a header-only (INTERFACE) target when the layer has no sources. DEPS are what
# the layer's public headers include (PUBLIC/INTERFACE); add PRIVATE ones with
# target_link_libraries(g4motion_NAME PRIVATE ...). cxx_std_20 travels with the target, so a
# consumer needs no CMAKE_CXX_STANDARD. With G4MOTION_INSTALL the library and its whole include/
# tree (detail/ headers too: public headers include them) are installed, the target into the
# export set g4motionTargets (cmake/G4motionInstall.cmake).
function(g4motion_layer name)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(_srcs)
    add_library(g4motion_${name} STATIC ${_srcs})
    set(_scope PUBLIC)
  else()
    add_library(g4motion_${name} INTERFACE)
    set(_scope INTERFACE)
  endif()
  target_include_directories(g4motion_${name} ${_scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(g4motion_${name} ${_scope} cxx_std_20)
  target_link_libraries(g4motion_${name} ${_scope} ${ARGN})
  set_target_properties(g4motion_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(g4motion::${name} ALIAS g4motion_${name})
  if(G4MOTION_INSTALL)
    install(TARGETS g4motion_${name} EXPORT g4motionTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()
