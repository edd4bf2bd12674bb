add_executable(evrace
  main.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_drive.cpp
  cmd_echo.cpp
  cmd_demo.cpp
  demo_events_only.cpp
  demo_detector.cpp
  demo_viewer.cpp
  demo_truth.cpp
  demo_tally.cpp
  demo_pictures.cpp
  cmd_bench.cpp
  cmd_bench_detector.cpp
  cmd_record.cpp
  cmd_play.cpp
  cmd_bag.cpp
  cmd_detect.cpp
  cmd_datagen.cpp
  cmd_train.cpp
  cmd_eval.cpp
  cmd_model.cpp
  cmd_params.cpp
  cmd_race.cpp
  cmd_launch.cpp
  cmd_bench_race.cpp
  cmd_bench_spin.cpp
  cmd_flightsim.cpp
  cmd_plan.cpp
  cmd_control.cpp
  cmd_monitor.cpp
  cmd_track.cpp
  race_setup.cpp
  progress.cpp)
target_include_directories(evrace PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(evrace PRIVATE evrace_recorder evrace_driver evrace_core evrace_events evrace_msgs
  evrace_nn evrace_sim evrace_sim_params
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# Libraries that land with later issues (components/CMakeLists.txt adds them when present).
foreach(lib evrace_viz evrace_detector evrace_sim_source evrace_train evrace_controller
    evrace_planner evrace_planner_node evrace_flightsim evrace_flightsim_node evrace_race
    evrace_launch)
  if(TARGET ${lib})
    target_link_libraries(evrace PRIVATE ${lib})
  endif()
endforeach()
evrace_warnings(evrace)
