# evrace_race: a whole race in one process, lockstep in sim time and deterministic (the flight
# simulator and the stack's DDS-free libraries advanced together), for `evrace race`,
# `evrace bench race` and the closed-loop test. The DDS participants run the same libraries.
add_library(evrace_race STATIC src/gate_source.cpp src/race_stack.cpp src/race_runner.cpp src/race_plot.cpp
  src/race_capture.cpp src/spin_test.cpp)
target_include_directories(evrace_race PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(evrace_race SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(evrace_race PUBLIC evrace_flightsim evrace_planner evrace_controller_law
  evrace_detector_core evrace_core evrace_msgs fmt::fmt PRIVATE evrace_planner_node evrace_recorder evrace_bag ${OpenCV_LIBS})
evrace_warnings(evrace_race)
