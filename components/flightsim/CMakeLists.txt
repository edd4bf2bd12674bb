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
