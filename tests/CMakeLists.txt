include(GoogleTest)
# One test executable per layer: tests/<layer>/*.cpp.
foreach(layer algebra motion fitting cli)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(_srcs)
    add_executable(test_${layer} ${_srcs})
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${layer} PRIVATE g4motion_cli GTest::gtest_main)
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 120
      PROPERTIES ENVIRONMENT "G4MOTION_BIN=$<TARGET_FILE:g4motion>;G4MOTION_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    add_dependencies(test_${layer} g4motion)
  endif()
endforeach()
