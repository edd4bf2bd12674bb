# Closed-loop tests: the offboard link against the PX4 emulator, the timed detector, and a short
# lockstep race (one gate, oracle) that must pass the gate, reproducibly.
if(NOT TARGET evrace_race)
  return()
endif()
file(GLOB EVRACE_TEST_RACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_race ${EVRACE_TEST_RACE_SOURCES})
target_link_libraries(test_race PRIVATE evrace_race evrace_flightsim GTest::gtest_main)
evrace_warnings(test_race)
gtest_discover_tests(test_race DISCOVERY_TIMEOUT 60)
