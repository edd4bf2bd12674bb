# evrace_launch: the launcher behind `evrace launch` (bringup/*.yaml): parse, validate and
# substitute a bringup file, then fork/exec and supervise its processes like `ros2 launch`.
# No DDS: the processes it starts are the participants.
add_library(evrace_launch STATIC
  src/child_process.cpp
  src/describe.cpp
  src/launch_file.cpp
  src/process_output.cpp
  src/signal_wake.cpp
  src/substitute.cpp
  src/supervisor.cpp)
target_include_directories(evrace_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evrace_launch PUBLIC fmt::fmt PRIVATE yaml-cpp)
evrace_warnings(evrace_launch)
