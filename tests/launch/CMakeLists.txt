# Launcher tests: bringup file parsing and its errors, args, host selection, and the supervisor
# running /bin/sh children (output prefixes, required processes, SIGINT / SIGTERM escalation).
if(NOT TARGET evrace_launch)
  return()
endif()
file(GLOB EVRACE_TEST_LAUNCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_launch ${EVRACE_TEST_LAUNCH_SOURCES})
target_link_libraries(test_launch PRIVATE evrace_launch GTest::gtest_main)
evrace_warnings(test_launch)
gtest_discover_tests(test_launch DISCOVERY_TIMEOUT 60)
