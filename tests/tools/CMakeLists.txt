# Command-line checks: run the built `evrace` binary on generated files and check exit codes,
# messages and outputs; plus unit tests of the progress bar (tools/progress.cpp).
if(NOT TARGET evrace)
  return()
endif()
add_executable(test_tools
  test_cli_support.cpp
  test_cli_info.cpp
  test_cli_convert.cpp
  test_progress.cpp
  ${PROJECT_SOURCE_DIR}/tools/progress.cpp)
target_include_directories(test_tools PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(test_tools PRIVATE evrace_events fmt::fmt nlohmann_json::nlohmann_json GTest::gtest_main)
# `evrace demo`: the CLI runs (a model file written with the detector library) and the truth rule.
if(TARGET evrace_detector AND TARGET evrace_train)
  target_sources(test_tools PRIVATE test_cli_demo.cpp test_demo_truth.cpp test_cli_model.cpp
    ${PROJECT_SOURCE_DIR}/tools/demo_truth.cpp ${PROJECT_SOURCE_DIR}/tests/detector/detector_test_util.cpp)
  target_include_directories(test_tools PRIVATE ${PROJECT_SOURCE_DIR}/tests/detector)
  target_link_libraries(test_tools PRIVATE evrace_detector evrace_train evrace_nn)
endif()
target_compile_definitions(test_tools PRIVATE
  EVRACE_BIN="$<TARGET_FILE:evrace>"
  EVRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EVRACE_SHARED_DATA_DIR="${EVRACE_SHARED_DATA_DIR}")
add_dependencies(test_tools evrace)
evrace_warnings(test_tools)
gtest_discover_tests(test_tools DISCOVERY_TIMEOUT 60)

# The parameter tables against the shipped params/*.yaml and the component READMEs.
add_executable(test_param_tables test_param_tables.cpp)
target_link_libraries(test_param_tables PRIVATE evrace_controller evrace_planner_node evrace_flightsim_node evrace_detector
  evrace_driver evrace_recorder evrace_sim_params evrace_sim_source evrace_core GTest::gtest_main)
target_compile_definitions(test_param_tables PRIVATE EVRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
evrace_warnings(test_param_tables)
gtest_discover_tests(test_param_tables DISCOVERY_TIMEOUT 60)

# Smoke: every subcommand this folder covers answers --help with exit code 0.
add_test(NAME evrace_help COMMAND $<TARGET_FILE:evrace> --help)
add_test(NAME evrace_info_help COMMAND $<TARGET_FILE:evrace> info --help)
add_test(NAME evrace_convert_help COMMAND $<TARGET_FILE:evrace> convert --help)
add_test(NAME evrace_demo_help COMMAND $<TARGET_FILE:evrace> demo --help)
add_test(NAME evrace_params_help COMMAND $<TARGET_FILE:evrace> params --help)
foreach(cmd plan control monitor race)
  add_test(NAME evrace_${cmd}_help COMMAND $<TARGET_FILE:evrace> ${cmd} --help)
endforeach()
# A bad parameter is an error naming the key, before any participant starts.
add_test(NAME evrace_control_bad_param COMMAND $<TARGET_FILE:evrace> control -p rate_hz:=1)
set_tests_properties(evrace_control_bad_param PROPERTIES PASS_REGULAR_EXPRESSION "controller.rate_hz = 1 is out of range")
add_test(NAME evrace_plan_bad_param COMMAND $<TARGET_FILE:evrace> plan -p confirm_windows:=0)
set_tests_properties(evrace_plan_bad_param PROPERTIES PASS_REGULAR_EXPRESSION "planner.confirm_windows = 0 is out of range")
add_test(NAME evrace_params_detector COMMAND $<TARGET_FILE:evrace> params detector --markdown)
add_test(NAME evrace_params_unknown COMMAND $<TARGET_FILE:evrace> params nosuchnode)
set_tests_properties(evrace_params_unknown PROPERTIES WILL_FAIL TRUE)
