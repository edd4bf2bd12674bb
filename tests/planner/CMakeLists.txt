# Race planner tests: its state machine on scripted detections (acquisition, association, hold,
# passage, laps) and bad input; its messages and the node over DDS.
if(NOT TARGET evrace_planner)
  return()
endif()
file(GLOB EVRACE_TEST_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_planner ${EVRACE_TEST_PLANNER_SOURCES})
target_link_libraries(test_planner PRIVATE evrace_planner evrace_planner_node GTest::gtest_main)
target_compile_definitions(test_planner PRIVATE EVRACE_QOS_FILE="${PROJECT_SOURCE_DIR}/params/qos/evrace_qos.xml")
evrace_warnings(test_planner)
gtest_discover_tests(test_planner DISCOVERY_TIMEOUT 60)
