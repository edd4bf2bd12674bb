# evrace_driver: publishes EventPacket from a pluggable event source (file, synthetic gate stream,
# or one registered at run time such as the recorder's bag source).
# The pipeline (source, packetizer, pacer) is a plain library; DriverNode adds DDS around it.
add_library(evrace_driver STATIC
  src/clock.cpp
  src/driver_loop.cpp
  src/driver_node.cpp
  src/driver_params.cpp
  src/file_source.cpp
  src/packet_message.cpp
  src/packet_monitor.cpp
  src/packetizer.cpp
  src/pacer.cpp
  src/source_registry.cpp
  src/synthetic_source.cpp)
target_include_directories(evrace_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_driver PUBLIC evrace_events evrace_core evrace_msgs fmt::fmt Threads::Threads)
evrace_warnings(evrace_driver)
