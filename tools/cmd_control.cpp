// evrace control: the controller participant. The paper's image-based law on the planner's target
// (/planner/target) and PX4 offboard control over its uXRCE-DDS topics: heartbeat, arming and
// offboard mode, take-off, body-frame velocity setpoints rotated to NED, landing; also
// geometry_msgs/TwistStamped on /controller/cmd_vel. Until Ctrl-C; one status line per second.
#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/controller/controller_node.hpp"
#include "evrace/controller/controller_params.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/shutdown.hpp"

namespace evrace::tools {

namespace {

struct ControlOptions {
  std::string params_file;
  std::vector<std::string> overrides;
  double speed = 0;
  NodeCli node;
  double duration_s = 0;
  bool quiet = false;
};

void run_control(const ControlOptions& o) {
  const std::string params_file = params_file_or_default(o.params_file, "controller");
  std::vector<std::string> overrides = o.overrides;
  if (o.speed > 0) overrides.push_back(fmt::format("v_long:={}", o.speed));
  const controller::ControllerNodeParams params = controller::load_controller_node_params(params_file, overrides);

  core::ShutdownSignal shutdown;
  controller::ControllerNode node(params,
                                 participant_options(controller::ControllerNode::default_participant(), o.node));
  fmt::print("evrace control: v_long {} m/s, k_lat {}, k_ver {}, k_yaw {}, {} Hz; take-off to {} m\n",
             params.law.v_long, params.law.k_lat, params.law.k_ver, params.law.k_yaw, params.rate_hz,
             params.offboard.takeoff_height_m);
  fmt::print("  subscribes /planner/target, /planner/race_status, /fmu/out/vehicle_odometry, "
             "/fmu/out/vehicle_status, /fmu/out/vehicle_command_ack; publishes "
             "/fmu/in/offboard_control_mode, /fmu/in/trajectory_setpoint, /fmu/in/vehicle_command, "
             "/controller/cmd_vel; Ctrl-C stops (PX4 then leaves offboard)\n");
  std::fflush(stdout);
  node.start();
  const int64_t start = core::monotonic_ns();
  controller::ControllerNodeCounters last{};
  while (shutdown.wait_for(std::chrono::seconds(1))) {
    const double t = static_cast<double>(core::monotonic_ns() - start) * 1e-9;
    const controller::ControllerNodeCounters c = node.counters();
    const core::StatsSnapshot w = node.take_latency_window();
    const core::StatsSnapshot in = node.take_input_latency_window();
    if (!o.quiet) {
      if (c.status == 0) {
        fmt::print("[control {:7.1f} s] waiting for PX4 (/fmu/out/vehicle_status)\n", t);
      } else {
        fmt::print("[control {:7.1f} s] {:8s} {:6s} | targets {:5.1f}/s | event->setpoint p50 {:.1f} "
                   "p99 {:.1f} ms (before the controller p50 {:.1f} ms) | commands {} | denied {}\n",
                   t, controller::phase_name(c.phase), controller::mode_name(c.mode),
                   static_cast<double>(c.targets - last.targets) / 1.0, w.latency_p50_ms,
                   w.latency_p99_ms, in.latency_p50_ms, c.commands_sent, c.denied_acks);
      }
      std::fflush(stdout);
    }
    last = c;
    if (o.duration_s > 0 && t >= o.duration_s) break;
  }
  node.stop();
  const controller::ControllerNodeCounters c = node.counters();
  const core::StatsSnapshot total = node.total_latency();
  fmt::print("evrace control: {} ticks, {} targets ({} rejected), {} odometry ({} rejected), {} "
             "status, {} commands sent, {} acks ({} not accepted), publish failures {}, planner "
             "lost {}, target deadlines missed {}; ended {}\n",
             c.ticks, c.targets, c.rejected_targets, c.odometry, c.rejected_odometry, c.status,
             c.commands_sent, c.acks, c.denied_acks, c.publish_failures, c.liveliness_lost,
             c.deadline_missed, controller::phase_name(c.phase));
  if (total.window_count > 0) {
    fmt::print("  event->setpoint latency over {} targets: p50 {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms\n",
               total.window_count, total.latency_p50_ms, total.latency_p99_ms, total.latency_max_ms);
  }
}

}  // namespace

void register_control(CLI::App& app) {
  auto o = std::make_shared<ControlOptions>();
  CLI::App* cmd = app.add_subcommand(
      "control", "Controller participant: the paper's image-based law on the planner's target, "
                 "PX4 offboard control over /fmu/in/* (px4_msgs v1.15)");
  cmd->add_option("--params", o->params_file,
                  "Parameter file (ROS 2 layout, node 'controller'); default params/controller.yaml if present");
  cmd->add_option("-p,--param", o->overrides, "Override a parameter: key:=value (repeatable)");
  cmd->add_option("--speed", o->speed, "Forward speed v_long [m/s] (the params file's otherwise)")
      ->check(CLI::Range(0.0, 10.0));
  add_node_cli(*cmd, o->node);
  cmd->add_option("--duration-s", o->duration_s, "Stop after this many seconds (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", o->quiet, "No per-second status lines");
  cmd->callback([o] { run_control(*o); });
}

}  // namespace evrace::tools
