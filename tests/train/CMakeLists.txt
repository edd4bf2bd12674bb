# test_train: training and evaluation (evrace_train) on small synthetic data sets written by the
# tests themselves (synthetic_dataset.cpp).
file(GLOB EVRACE_TEST_TRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TARGET evrace_train OR NOT EVRACE_TEST_TRAIN_SOURCES)
  return()
endif()
add_executable(test_train ${EVRACE_TEST_TRAIN_SOURCES})
target_link_libraries(test_train PRIVATE evrace_train evrace_events evrace_nn fmt::fmt nlohmann_json::nlohmann_json GTest::gtest_main)
evrace_warnings(test_train)
gtest_discover_tests(test_train DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
