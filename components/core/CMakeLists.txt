# evrace_core: the DDS runtime shared by every node (participant and QoS from XML, typed
# publishers/subscribers, ROS names, parameters, logging, clocks, shutdown, diagnostics).
add_library(evrace_core STATIC
  src/clock.cpp
  src/diagnostics.cpp
  src/logging.cpp
  src/param_table.cpp
  src/params.cpp
  src/participant.cpp
  src/publisher.cpp
  src/px4_messages.cpp
  src/shutdown.cpp
  src/stats.cpp
  src/subscriber.cpp
  src/topic_names.cpp)
target_include_directories(evrace_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_core
  PUBLIC evrace_msgs fastrtps fastcdr fmt::fmt yaml-cpp Threads::Threads
  PRIVATE tinyxml2::tinyxml2)  # Fast DDS's own XML parser (found with fastrtps): line numbers
target_compile_definitions(evrace_core PRIVATE
  EVRACE_SOURCE_QOS_FILE="${PROJECT_SOURCE_DIR}/params/qos/evrace_qos.xml")
evrace_warnings(evrace_core)

# evrace_interfaces: the stack's topic names (core/interfaces.hpp), header-only, for libraries
# without DDS (the detector core) that still name the topics' defaults.
add_library(evrace_interfaces INTERFACE)
target_include_directories(evrace_interfaces INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
