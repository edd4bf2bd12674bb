# evrace_recorder: records DDS topics into rosbag2 folders (MCAP) and plays bags back onto DDS.
# The bag writing/reading and comparison parts are plain code; Recorder and Player add DDS.
add_library(evrace_recorder STATIC
  src/qos_mapping.cpp
  src/raw_type.cpp
  src/bag_info.cpp
  src/bag_source.cpp
  src/player.cpp
  src/player_params.cpp
  src/recorder.cpp
  src/recorder_params.cpp
  src/ros_names.cpp
  src/rosbag_writer.cpp)
target_include_directories(evrace_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# evrace_driver for the EventSource interface of BagSource (the driver does not link back).
target_link_libraries(evrace_recorder PUBLIC evrace_bag evrace_core evrace_driver evrace_events evrace_msgs fmt::fmt Threads::Threads)
evrace_warnings(evrace_recorder)
