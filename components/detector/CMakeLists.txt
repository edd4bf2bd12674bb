# evrace_detector_core: the gate detector without DDS (windows of events -> network -> boxes in
# sensor pixels). `evrace eval`, the trainer's validation, `bench detector`, `detect` and the demo
# all run windows through its WindowInference, so AP is measured on the path that flies.
add_library(evrace_detector_core STATIC
  src/detection_pipeline.cpp
  src/detector_model.cpp
  src/model_contract.cpp
  src/offline_detect.cpp
  src/window_assembler.cpp
  src/window_inference.cpp)
target_include_directories(evrace_detector_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_detector_core PUBLIC evrace_nn evrace_events evrace_interfaces fmt::fmt Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
evrace_warnings(evrace_detector_core)

# evrace_detector: the parameters and the DDS node (DetectorNode) around the core.
add_library(evrace_detector STATIC
  src/detection_message.cpp
  src/detector_config.cpp
  src/detector_node.cpp
  src/latest_window_queue.cpp
  src/packet_intake.cpp)
target_include_directories(evrace_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_detector PUBLIC evrace_detector_core evrace_nn evrace_events evrace_core evrace_msgs
  fmt::fmt Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
# Relative model paths fall back to the source tree (models/gate_detector.evnn when shipped).
target_compile_definitions(evrace_detector PRIVATE EVRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
evrace_warnings(evrace_detector)
