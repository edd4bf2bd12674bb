# Recorder, player, bag info/recover tests (ctest prefix "recorder.") and the live-session
# interop check against @mcap/core.
add_executable(test_recorder
  test_bag_source.cpp
  test_bag_drive_source.cpp
  test_player_dds.cpp
  test_recorder_dds.cpp
  test_recorder_params.cpp
  test_ros_names.cpp
  test_rosbag_writer.cpp)
target_link_libraries(test_recorder PRIVATE evrace_recorder evrace_driver evrace_events bag_test_util GTest::gtest_main)
target_include_directories(test_recorder PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/bag)
target_compile_definitions(test_recorder PRIVATE
  EVRACE_QOS_FILE="${PROJECT_SOURCE_DIR}/params/qos/evrace_qos.xml"
  EVRACE_RECORDER_YAML="${PROJECT_SOURCE_DIR}/params/recorder.yaml"
  EVRACE_SHARED_DATA_DIR="${EVRACE_SHARED_DATA_DIR}"
  EVRACE_PLAYBACK_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/playback/golden")
evrace_warnings(test_recorder)
gtest_discover_tests(test_recorder TEST_PREFIX recorder. DISCOVERY_TIMEOUT 60)

# A live session (evrace drive -> evrace record, two processes) validated by @mcap/core.
set(interop_dir ${PROJECT_SOURCE_DIR}/tests/interop)
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME interop.recorded_bag
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/recorded_bag_check.mjs
            $<TARGET_FILE:evrace> ${CMAKE_CURRENT_BINARY_DIR}/recorded_bag ${interop_dir})
else()
  add_test(NAME interop.recorded_bag COMMAND ${CMAKE_COMMAND} -P ${interop_dir}/missing_node.cmake)
endif()
# The QoS file is found by the default lookup (the source tree's params/qos/evrace_qos.xml).
set_tests_properties(interop.recorded_bag PROPERTIES TIMEOUT 120)

# Load for bench_record.sh (detections + setpoints bag).
add_executable(recorder_make_load_bag make_load_bag_main.cpp)
target_link_libraries(recorder_make_load_bag PRIVATE evrace_recorder bag_test_util)
target_include_directories(recorder_make_load_bag PRIVATE ${PROJECT_SOURCE_DIR}/tests/bag)
evrace_warnings(recorder_make_load_bag)
