# Race planner tests: its state machine on scripted detections (acquisition, association, hold,
# passage, laps) and bad input.
if(NOT TARGET evrace_planner)
  return()
endif()
file(GLOB EVRACE_TEST_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_planner ${EVRACE_TEST_PLANNER_SOURCES})
target_link_libraries(test_planner PRIVATE evrace_planner GTest::gtest_main)
evrace_warnings(test_planner)
gtest_discover_tests(test_planner DISCOVERY_TIMEOUT 60)
