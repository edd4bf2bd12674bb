add_executable(evrace
  main.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_drive.cpp
  cmd_echo.cpp
  cmd_demo.cpp
  cmd_bench.cpp
  cmd_record.cpp
  cmd_play.cpp
  cmd_bag.cpp
  progress.cpp)
target_include_directories(evrace PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(evrace PRIVATE evrace_recorder evrace_driver evrace_core evrace_events evrace_msgs
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
evrace_warnings(evrace)
