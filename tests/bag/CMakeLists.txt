# Bag layer tests (MCAP, rosbag2 metadata, .db3) and the node interop check against @mcap/core.

add_library(bag_test_util STATIC bag_test_util.cpp)
target_link_libraries(bag_test_util PUBLIC evrace_bag evrace_events)
target_include_directories(bag_test_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
evrace_warnings(bag_test_util)

add_executable(test_bag
  test_bag_reader.cpp
  test_mcap_bad_input.cpp
  test_mcap_crash.cpp
  test_mcap_round_trip.cpp
  test_rosbag2_metadata.cpp
  test_sqlite_real_bag.cpp)
target_link_libraries(test_bag PRIVATE bag_test_util GTest::gtest_main)
# White-box: the CRC test uses the library's internal crc32.hpp.
target_include_directories(test_bag PRIVATE ${PROJECT_SOURCE_DIR}/components/bag/src)
target_compile_definitions(test_bag PRIVATE
  EVRACE_SHARED_DATA_DIR="${EVRACE_SHARED_DATA_DIR}")
evrace_warnings(test_bag)
gtest_discover_tests(test_bag TEST_PREFIX "bag." DISCOVERY_TIMEOUT 60)

# Writes the captures that tests/interop/mcap_check.mjs opens with @mcap/core.
add_executable(bag_interop_write interop_write_main.cpp)
target_link_libraries(bag_interop_write PRIVATE bag_test_util nlohmann_json::nlohmann_json)
evrace_warnings(bag_interop_write)

set(interop_dir ${PROJECT_SOURCE_DIR}/tests/interop)
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME interop.mcap_core
    COMMAND ${NODE_EXECUTABLE} ${interop_dir}/mcap_check.mjs
            $<TARGET_FILE:bag_interop_write> ${CMAKE_CURRENT_BINARY_DIR}/interop_mcap)
else()
  add_test(NAME interop.mcap_core
    COMMAND ${CMAKE_COMMAND} -P ${interop_dir}/missing_node.cmake)
endif()
set_tests_properties(interop.mcap_core PROPERTIES TIMEOUT 120)
