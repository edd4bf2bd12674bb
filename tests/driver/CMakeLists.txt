file(GLOB EVRACE_TEST_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_driver ${EVRACE_TEST_DRIVER_SOURCES})
target_link_libraries(test_driver PRIVATE evrace_driver evrace_core evrace_events GTest::gtest_main)
target_compile_definitions(test_driver PRIVATE
  EVRACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  EVRACE_SHARED_DATA_DIR="${EVRACE_SHARED_DATA_DIR}")
evrace_warnings(test_driver)
gtest_discover_tests(test_driver DISCOVERY_TIMEOUT 60)
