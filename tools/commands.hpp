#pragma once
// Each `evrace` subcommand lives in its own file and registers itself on the CLI11 app.
// A subcommand's callback throws on failure; main() prints the message and exits non-zero.

#include <CLI/CLI.hpp>

namespace evrace::tools {

void register_info(CLI::App& app);       // cmd_info.cpp
void register_convert(CLI::App& app);    // cmd_convert.cpp
void register_drive(CLI::App& app);      // cmd_drive.cpp
void register_echo(CLI::App& app);       // cmd_echo.cpp: subscribe and print rate/latency
void register_demo(CLI::App& app);       // cmd_demo.cpp: the README's main job
void register_record(CLI::App& app);     // cmd_record.cpp: topics -> rosbag2 folder (MCAP)
void register_play(CLI::App& app);       // cmd_play.cpp: bag -> topics
void register_bag(CLI::App& app);        // cmd_bag.cpp: `evrace bag info | recover`
void register_detect(CLI::App& app);     // cmd_detect.cpp: live detector participant / offline over a file
void register_datagen(CLI::App& app);    // cmd_datagen.cpp: simulated N-AU-DR dataset
void register_train(CLI::App& app);      // cmd_train.cpp: the paper's training stages
void register_eval(CLI::App& app);       // cmd_eval.cpp: average precision reports
void register_model(CLI::App& app);      // cmd_model.cpp: `evrace model info | stamp`
void register_params(CLI::App& app);     // cmd_params.cpp: a node's params file from its table
void register_launch(CLI::App& app);     // cmd_launch.cpp: run a bringup file's processes (like ros2 launch)
void register_race(CLI::App& app);       // cmd_race.cpp: one lockstep simulated race
void register_flightsim(CLI::App& app);  // cmd_flightsim.cpp: simulated PX4 drone + world + event camera over DDS
void register_plan(CLI::App& app);       // cmd_plan.cpp: race planner participant (detections -> target gate)
void register_control(CLI::App& app);    // cmd_control.cpp: controller participant (target -> PX4 offboard)
void register_monitor(CLI::App& app);    // cmd_monitor.cpp: the race at a glance, one line per second (ground)
void register_track(CLI::App& app);      // cmd_track.cpp: a track's gates and its gate map
void register_bench(CLI::App& app);      // cmd_bench.cpp: `evrace bench transport` (decode and file figures: benchmarks/)

// `evrace bench detector` (cmd_bench_detector.cpp), added to the bench subcommand by register_bench.
void register_bench_detector(CLI::App& bench);
// `evrace bench race` (cmd_bench_race.cpp): lockstep races on random tracks, detector vs oracle.
void register_bench_race(CLI::App& bench);
// `evrace bench spin` (cmd_bench_spin.cpp): the paper's spin test (Table III) in the simulator.
void register_bench_spin(CLI::App& bench);

}  // namespace evrace::tools
