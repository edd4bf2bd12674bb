add_executable(test_core
  test_clock_logging.cpp
  test_dds_roundtrip.cpp
  test_param_table.cpp
  test_params.cpp
  test_qos_profiles.cpp
  test_shutdown.cpp
  test_stats.cpp
  test_topic_names.cpp)
target_link_libraries(test_core PRIVATE evrace_core GTest::gtest_main)
target_compile_definitions(test_core PRIVATE
  EVRACE_QOS_FILE="${PROJECT_SOURCE_DIR}/params/qos/evrace_qos.xml")
evrace_warnings(test_core)
# Fast DDS 2.9.1 itself trips ASan's new-delete-type-mismatch check when a DataWriter is deleted
# (inside RTPSWriter::~RTPSWriter); everything else stays checked in sanitizer builds.
set(core_test_env "")
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(core_test_env ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0")
endif()
gtest_discover_tests(test_core TEST_PREFIX core. DISCOVERY_TIMEOUT 60
  PROPERTIES ${core_test_env})
