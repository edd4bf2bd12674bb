# Controller tests: the control law, saturation, acceleration limits and failsafe timings against
# a fake clock (the inputs carry their times), bad input, parameters; the node over DDS against a
# scripted PX4 (conformance: heartbeat, commands, NED frames, QoS).
if(NOT TARGET evrace_controller)
  return()
endif()
file(GLOB EVRACE_TEST_CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_controller ${EVRACE_TEST_CONTROLLER_SOURCES})
target_link_libraries(test_controller PRIVATE evrace_controller evrace_core GTest::gtest_main)
target_compile_definitions(test_controller PRIVATE EVRACE_QOS_FILE="${PROJECT_SOURCE_DIR}/params/qos/evrace_qos.xml")
evrace_warnings(test_controller)
gtest_discover_tests(test_controller DISCOVERY_TIMEOUT 60)
