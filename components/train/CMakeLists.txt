# evrace_train: training and evaluation of the detectors (SPEC.md sections 5 and 7): data-set
# scanning, labelled windows, lanes, the paper's stages, checkpoints, average precision, reports.
# No DDS; plots through evrace_viz.
add_library(evrace_train STATIC
  src/dataset.cpp
  src/recording_windows.cpp
  src/feature_cache.cpp
  src/lane_streamer.cpp
  src/lane_model.cpp
  src/average_precision.cpp
  src/evaluator.cpp
  src/reports.cpp
  src/stages.cpp
  src/checkpoint.cpp
  src/dormant_units.cpp
  src/trainer.cpp)
target_include_directories(evrace_train PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_train PUBLIC evrace_events evrace_nn evrace_detector_core PRIVATE evrace_viz fmt::fmt nlohmann_json::nlohmann_json)
evrace_warnings(evrace_train)
