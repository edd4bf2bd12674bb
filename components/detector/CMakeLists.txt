# evrace_detector: the gate detector (windows of events -> sparse recurrent network -> boxes in
# sensor pixels). The pipeline is a plain library (no DDS); DetectorNode is the DDS adapter.
add_library(evrace_detector STATIC
  src/detection_message.cpp
  src/detection_pipeline.cpp
  src/detector_config.cpp
  src/detector_model.cpp
  src/detector_node.cpp
  src/latest_window_queue.cpp
  src/offline_detect.cpp
  src/packet_intake.cpp
  src/window_assembler.cpp
  src/window_inference.cpp)
target_include_directories(evrace_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_detector PUBLIC evrace_nn evrace_events evrace_core evrace_msgs
  fmt::fmt Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
# Relative model paths fall back to the source tree (models/gate_detector.evnn when shipped).
target_compile_definitions(evrace_detector PRIVATE EVRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
evrace_warnings(evrace_detector)
