# The install rules of the package beyond the layers' own (cmake/G4motionWarnings.cmake,
# g4motion_layer): the exported targets, the package configuration and its version file under
# <libdir>/cmake/g4motion/, so that a consumer writes
#   find_package(g4motion 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE g4motion::fitting)
# Included from the top level when G4MOTION_INSTALL is on, after the layers are defined.
include(CMakePackageConfigHelpers)

set(G4MOTION_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/g4motion CACHE STRING
    "Where the g4motion CMake package files are installed (relative to the prefix)")
mark_as_advanced(G4MOTION_INSTALL_CMAKEDIR)

# What g4motionConfig.cmake looks for: the exported layers and the packages their interfaces name.
set(G4MOTION_HAVE_FITTING OFF)
set(G4MOTION_HAVE_IO OFF)
set(G4MOTION_EXPORTED_LAYERS algebra motion)
if(TARGET g4motion_fitting)
  set(G4MOTION_HAVE_FITTING ON)
  list(APPEND G4MOTION_EXPORTED_LAYERS fitting)
endif()
if(TARGET g4motion_io)
  set(G4MOTION_HAVE_IO ON)
  list(APPEND G4MOTION_EXPORTED_LAYERS calc io app)
endif()

install(EXPORT g4motionTargets NAMESPACE g4motion:: FILE g4motionTargets.cmake
        DESTINATION ${G4MOTION_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/g4motionConfig.cmake.in
  ${PROJECT_BINARY_DIR}/g4motionConfig.cmake INSTALL_DESTINATION ${G4MOTION_INSTALL_CMAKEDIR})
# 0.x: SameMajorVersion accepts any 0.y ≥ the requested one.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/g4motionConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/g4motionConfig.cmake ${PROJECT_BINARY_DIR}/g4motionConfigVersion.cmake
        DESTINATION ${G4MOTION_INSTALL_CMAKEDIR})
