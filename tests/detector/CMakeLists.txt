# Detector tests: windowing, resets, sensor-pixel boxes, latest-wins, params, model files, the
# offline run (library and `evrace detect`), and a DDS round trip through DetectorNode.
if(NOT TARGET evrace_detector)
  return()
endif()
file(GLOB EVRACE_TEST_DETECTOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_detector ${EVRACE_TEST_DETECTOR_SOURCES})
target_link_libraries(test_detector PRIVATE evrace_detector evrace_driver evrace_nn evrace_events
  evrace_core nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_detector PRIVATE
  EVRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EVRACE_QOS_FILE="${PROJECT_SOURCE_DIR}/params/qos/evrace_qos.xml")
# The command-line tests run the built binary (helpers shared with tests/tools).
if(TARGET evrace)
  target_sources(test_detector PRIVATE ${PROJECT_SOURCE_DIR}/tests/tools/test_cli_support.cpp)
  target_include_directories(test_detector PRIVATE ${PROJECT_SOURCE_DIR}/tests/tools)
  target_compile_definitions(test_detector PRIVATE EVRACE_BIN="$<TARGET_FILE:evrace>" EVRACE_HAVE_BIN=1)
  add_dependencies(test_detector evrace)
  add_test(NAME evrace_detect_help COMMAND $<TARGET_FILE:evrace> detect --help)
endif()
evrace_warnings(test_detector)
gtest_discover_tests(test_detector DISCOVERY_TIMEOUT 60)
