file(GLOB EVRACE_TEST_EVENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_events ${EVRACE_TEST_EVENTS_SOURCES})
target_link_libraries(test_events PRIVATE evrace_events GTest::gtest_main)
target_compile_definitions(test_events PRIVATE
  EVRACE_SHARED_DATA_DIR="${EVRACE_SHARED_DATA_DIR}")
evrace_warnings(test_events)
gtest_discover_tests(test_events DISCOVERY_TIMEOUT 60)
