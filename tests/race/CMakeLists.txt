# Closed-loop tests: the offboard link against the PX4 emulator, the timed detector, and a short
# lockstep race (one gate, oracle) that must pass the gate, reproducibly; the golden capture's
# replay into the stack (golden/, made by `evrace race --capture`).
if(NOT TARGET evrace_race)
  return()
endif()
file(GLOB EVRACE_TEST_RACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_race ${EVRACE_TEST_RACE_SOURCES})
target_link_libraries(test_race PRIVATE evrace_race evrace_flightsim evrace_bag GTest::gtest_main)
target_compile_definitions(test_race PRIVATE EVRACE_RACE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  EVRACE_GATE_MAPS_DIR="${PROJECT_SOURCE_DIR}/params/gate_maps")
evrace_warnings(test_race)
gtest_discover_tests(test_race DISCOVERY_TIMEOUT 60)

# The closed loop over DDS, as separate processes (evrace launch): flight simulator, planner on
# the simulator's truth boxes, controller; one gate; must finish (exit 0). Real time, ~10 s. Its
# own domain (231): the other DDS tests pick domains 1..230 from their pid, so never this one.
# The planner is map-aided, with the track's map written by `evrace track` first.
add_test(NAME race.one_gate_map
  COMMAND $<TARGET_FILE:evrace> track random:3:1 --map ${CMAKE_CURRENT_BINARY_DIR}/random_3_1_map.yaml)
set_tests_properties(race.one_gate_map PROPERTIES FIXTURES_SETUP race_one_gate_map)
add_test(NAME race.dds_oracle_one_gate
  COMMAND $<TARGET_FILE:evrace> launch bringup/race_oracle.yaml --arg track=random:3:1
    --arg gate_map=${CMAKE_CURRENT_BINARY_DIR}/random_3_1_map.yaml
    --arg out=${CMAKE_CURRENT_BINARY_DIR}/dds_oracle_one_gate --arg time_limit_s=40 --no-color
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(race.dds_oracle_one_gate PROPERTIES ENVIRONMENT "ROS_DOMAIN_ID=231" TIMEOUT 180
  FIXTURES_REQUIRED race_one_gate_map)
