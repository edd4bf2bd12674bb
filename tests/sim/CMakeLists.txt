# test_sim: the simulator library (no DDS). test_sim_params: the YAML loader, which links
# evrace_core (and so the generated message types); it is a separate executable so that the
# simulator tests build without them.
add_executable(test_sim
  test_geometry.cpp
  test_scene.cpp
  test_renderer.cpp
  test_labels.cpp
  test_trajectory.cpp
  test_event_model.cpp
  test_event_noise.cpp
  test_simulator.cpp
  test_dataset.cpp
  test_simd_paths.cpp)
target_link_libraries(test_sim PRIVATE evrace_sim nlohmann_json::nlohmann_json GTest::gtest_main)
evrace_warnings(test_sim)
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60)

add_executable(test_sim_params test_sim_params.cpp)
target_link_libraries(test_sim_params PRIVATE evrace_sim_params GTest::gtest_main)
target_compile_definitions(test_sim_params PRIVATE
  EVRACE_SIM_PARAMS_FILE="${PROJECT_SOURCE_DIR}/params/sim.yaml")
evrace_warnings(test_sim_params)
gtest_discover_tests(test_sim_params DISCOVERY_TIMEOUT 60)

# test_sim_source: the simulator as the driver's "sim" source (links the driver, so DDS types).
add_executable(test_sim_source test_sim_source.cpp)
target_link_libraries(test_sim_source PRIVATE evrace_sim_source GTest::gtest_main)
evrace_warnings(test_sim_source)
gtest_discover_tests(test_sim_source DISCOVERY_TIMEOUT 60)
