// evrace plan: the race planner participant (the paper's "largest box is the next gate", with
// association, hold, passage and laps): /detector/detections -> /planner/target and
// /planner/race_status, until Ctrl-C. One status line per second.
#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/planner/planner_node.hpp"
#include "evrace/planner/planner_params.hpp"

namespace evrace::tools {

namespace {

struct PlanOptions {
  std::string params_file;
  std::vector<std::string> overrides;
  int gates = 0;
  int laps = 0;
  std::optional<std::string> gate_map;
  NodeCli node;
  double duration_s = 0;
  bool quiet = false;
};

void run_plan(const PlanOptions& o) {
  const std::string params_file = params_file_or_default(o.params_file, "planner");
  std::vector<std::string> overrides = o.overrides;
  if (o.gates > 0) overrides.push_back(fmt::format("gate_count:={}", o.gates));
  if (o.laps > 0) overrides.push_back(fmt::format("laps:={}", o.laps));
  if (o.gate_map) overrides.push_back(fmt::format("gate_map:='{}'", *o.gate_map));
  const planner::PlannerNodeParams loaded = planner::load_planner_params(params_file, overrides);

  core::ShutdownSignal shutdown;
  planner::PlannerNode node(loaded, participant_options(planner::PlannerNode::default_participant(), o.node));
  const planner::PlannerNodeParams& params = node.params();  // gate_count from the gate map, if any
  fmt::print("evrace plan: {} gates x {} laps, confirm {} windows, hold {} s; {}\n",
             params.planner.gate_count, params.planner.laps, params.planner.confirm_windows,
             params.planner.hold_s,
             params.gate_map.empty() ? std::string("reactive (the paper's planner)")
                                     : fmt::format("map-aided ({}; pose from PX4's odometry)", params.gate_map));
  fmt::print("  subscribes {} (vision_msgs/msg/Detection2DArray), publishes {} "
             "(evrace_msgs/msg/TargetGate) and {} (evrace_msgs/msg/RaceStatus); Ctrl-C stops\n",
             node.input_topic(), node.target_topic(), node.status_topic());
  std::fflush(stdout);
  node.start();
  const int64_t start = core::monotonic_ns();
  while (shutdown.wait_for(std::chrono::seconds(1))) {
    const double t = static_cast<double>(core::monotonic_ns() - start) * 1e-9;
    const planner::PlannerNodeCounters c = node.counters();
    const core::StatsSnapshot w = node.take_latency_window();
    const planner::TargetDecision d = node.last();
    if (!o.quiet) {
      if (c.messages == 0) {
        fmt::print("[plan {:7.1f} s] waiting for detections (publishers matched: {})\n", t,
                   node.matched_publishers());
      } else {
        fmt::print("[plan {:7.1f} s] {:5.1f} windows/s | {:9s} | gate {}/{} lap {}/{} | passed {} | "
                   "stamp->target p50 {:.1f} p99 {:.1f} ms | rejected boxes {}\n",
                   t, w.rate_hz, planner::state_name(d.state), d.gate_index + 1,
                   params.planner.gate_count, d.lap + 1, params.planner.laps, d.gates_passed,
                   w.latency_p50_ms, w.latency_p99_ms, c.planner.rejected_boxes);
      }
      std::fflush(stdout);
    }
    if (o.duration_s > 0 && t >= o.duration_s) break;
  }
  node.stop();
  const planner::PlannerNodeCounters c = node.counters();
  const planner::TargetDecision d = node.last();
  fmt::print("evrace plan: {} windows, {} targets published; acquisitions {}, passages {}, drops {}; "
             "rejected boxes {}, rejected windows {}; gates passed {} ({}); errors {}, publish "
             "failures {}\n",
             c.messages, c.targets_published, c.planner.acquisitions, c.planner.passages,
             c.planner.drops, c.planner.rejected_boxes, c.planner.rejected_windows, d.gates_passed,
             d.finished ? "finished" : "not finished", c.errors, c.publish_failures);
  if (!params.gate_map.empty()) {
    fmt::print("  map: {} poses ({} rejected), {} passages by the map, {} boxes not where it put the next "
               "gate, {} windows around a passed gate's frame\n",
               c.odometry, c.rejected_odometry, c.planner.map_passages, c.planner.map_rejected_boxes,
               c.planner.detour_windows);
  }
  const core::StatsSnapshot total = node.total_latency();
  if (total.window_count > 0) {
    fmt::print("  latency: last event of the window -> target published p50 {:.2f} p99 {:.2f} ms over {} "
               "windows\n",
               total.latency_p50_ms, total.latency_p99_ms, total.window_count);
  }
}

}  // namespace

void register_plan(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Race planner participant: detections -> target gate (largest box, association, "
              "hold, passage, laps) over DDS");
  cmd->add_option("--params", o->params_file,
                  "Parameter file (ROS 2 layout, node 'planner'); default params/planner.yaml if present");
  cmd->add_option("-p,--param", o->overrides, "Override a parameter: key:=value (repeatable)");
  cmd->add_option("--gates", o->gates, "Gates in a lap (the params file's gate_count otherwise)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--laps", o->laps, "Laps (the params file's laps otherwise)")->check(CLI::Range(1, 1000));
  cmd->add_option("--gate-map", o->gate_map,
                  "Gate map file (`evrace track TRACK --map FILE`): the map-aided planner, beyond the "
                  "paper; '' = the paper's reactive planner (the params file's gate_map otherwise)");
  add_node_cli(*cmd, o->node);
  cmd->add_option("--duration-s", o->duration_s, "Stop after this many seconds (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", o->quiet, "No per-second status lines");
  cmd->callback([o] { run_plan(*o); });
}

}  // namespace evrace::tools
