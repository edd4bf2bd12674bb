# Message type tests: CDR test vector, round trips, DDS names, schema texts, and the
# independent node peer (tests/interop) that decodes/encodes our CDR from the .msg texts.

# Sample messages shared by the tests and the interop dump.
add_library(msgs_test_samples STATIC sample_messages.cpp)
target_link_libraries(msgs_test_samples PUBLIC evrace_msgs nlohmann_json::nlohmann_json)
target_include_directories(msgs_test_samples PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
evrace_warnings(msgs_test_samples)

add_executable(test_msgs
  msg_definition.cpp
  test_cdr_vector.cpp
  test_corrupt_payload.cpp
  test_round_trip.cpp
  test_schema_text.cpp
  test_type_names.cpp)
target_link_libraries(test_msgs PRIVATE msgs_test_samples GTest::gtest_main)
target_compile_definitions(test_msgs PRIVATE EVRACE_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")
evrace_warnings(test_msgs)
gtest_discover_tests(test_msgs TEST_PREFIX "msgs." DISCOVERY_TIMEOUT 60)

add_executable(msgs_interop_dump interop_dump_main.cpp)
target_link_libraries(msgs_interop_dump PRIVATE msgs_test_samples)
evrace_warnings(msgs_interop_dump)

# The node peer: @foxglove/rosmsg + @foxglove/rosmsg2-serialization (installed by
# `bash tools/quickstart.sh test`, which runs npm ci in tests/interop).
set(interop_dir ${PROJECT_SOURCE_DIR}/tests/interop)
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME interop.foxglove_cdr
    COMMAND ${NODE_EXECUTABLE} ${interop_dir}/cdr_check.mjs
            $<TARGET_FILE:msgs_interop_dump> ${CMAKE_CURRENT_BINARY_DIR}/interop_samples)
else()
  add_test(NAME interop.foxglove_cdr
    COMMAND ${CMAKE_COMMAND} -P ${interop_dir}/missing_node.cmake)
endif()
set_tests_properties(interop.foxglove_cdr PROPERTIES TIMEOUT 120)
