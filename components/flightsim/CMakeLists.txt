# evrace_flightsim: the simulated drone without DDS: PX4's velocity loop (multicopter.hpp), the
# part of PX4 offboard control talks to (px4_emulator.hpp), race tracks, the referee (gate
# passages and crashes from the true path) and the event camera flown along the drone's pose.
add_library(evrace_flightsim STATIC
  src/multicopter.cpp
  src/px4_emulator.cpp
  src/track.cpp
  src/referee.cpp
  src/flight_camera.cpp)
target_include_directories(evrace_flightsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_flightsim PUBLIC evrace_sim evrace_interfaces Eigen3::Eigen fmt::fmt)
evrace_warnings(evrace_flightsim)

# evrace_flightsim_node: the same classes as a real-time Fast DDS participant (FlightsimNode,
# `evrace flightsim`): PX4's /fmu topics, the truth on /flightsim/*, the event camera on
# /event_camera/events (the driver's packetizer and message layout); its parameters
# (params/flightsim.yaml, core::ParamTable); the race video (race_video.hpp, evrace_viz).
add_library(evrace_flightsim_node STATIC src/flightsim_params.cpp src/flightsim_node.cpp src/race_video.cpp)
target_include_directories(evrace_flightsim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_flightsim_node PUBLIC evrace_flightsim evrace_core evrace_msgs
  evrace_driver evrace_viz fmt::fmt Threads::Threads)
evrace_warnings(evrace_flightsim_node)
