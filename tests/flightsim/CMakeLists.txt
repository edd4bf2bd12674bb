# Flight simulator tests: the velocity-loop model, the PX4 emulator's offboard rules and frames,
# the referee, tracks, the pose history.
if(NOT TARGET evrace_flightsim)
  return()
endif()
file(GLOB EVRACE_TEST_FLIGHTSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_flightsim ${EVRACE_TEST_FLIGHTSIM_SOURCES})
target_link_libraries(test_flightsim PRIVATE evrace_flightsim evrace_controller_law GTest::gtest_main)
evrace_warnings(test_flightsim)
gtest_discover_tests(test_flightsim DISCOVERY_TIMEOUT 60)
