# Flight simulator tests: the velocity-loop model, the PX4 emulator's offboard rules and frames,
# the referee, tracks, the pose history; the DDS node against a fake controller and its
# parameters (ctest names flightsim.*).
if(NOT TARGET evrace_flightsim)
  return()
endif()
file(GLOB EVRACE_TEST_FLIGHTSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_flightsim ${EVRACE_TEST_FLIGHTSIM_SOURCES})
target_link_libraries(test_flightsim PRIVATE evrace_flightsim evrace_flightsim_node
  evrace_controller_law GTest::gtest_main)
target_compile_definitions(test_flightsim PRIVATE
  EVRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EVRACE_QOS_FILE="${PROJECT_SOURCE_DIR}/params/qos/evrace_qos.xml")
evrace_warnings(test_flightsim)
gtest_discover_tests(test_flightsim TEST_PREFIX flightsim. DISCOVERY_TIMEOUT 60)
if(TARGET evrace)
  add_test(NAME flightsim.evrace_flightsim_help COMMAND $<TARGET_FILE:evrace> flightsim --help)
endif()
