// evrace flightsim: the flight simulator as a real-time Fast DDS participant (PX4 offboard
// interface on /fmu/*, the truth on /flightsim/*, the drone's event camera on
// /event_camera/events) until the race ends or Ctrl-C; one status line per second, a summary,
// and with --out the trajectory picture and a JSON summary.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/px4_interface.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/flightsim/flightsim_node.hpp"
#include "evrace/flightsim/flightsim_params.hpp"
#include "evrace/race/race_plot.hpp"
#include "evrace/race/race_runner.hpp"

namespace evrace::tools {

namespace {

namespace fs = std::filesystem;
namespace px4 = core::px4;

constexpr int kExitRaceNotFinished = 3;

struct FlightsimOptions {
  std::string params_file;
  std::vector<std::string> overrides;
  std::string track;
  std::optional<int> laps;
  std::optional<double> light;
  std::string out = "race_out";
  NodeCli node;
  bool quiet = false;
  bool any_end_ok = false;
  bool video = false;
};

// CLI flags become ParamFile overrides, so they get the same checks and messages as the YAML.
std::vector<std::string> to_overrides(const FlightsimOptions& o) {
  std::vector<std::string> out = o.overrides;
  if (!o.track.empty()) out.push_back("track:=" + driver::yaml_quote(o.track));
  if (o.laps) out.push_back(fmt::format("laps:={}", *o.laps));
  if (o.light) out.push_back(fmt::format("light:={}", *o.light));
  return out;
}

std::string nav_state_name(uint8_t s) {
  switch (s) {
    case px4::kNavStatePosctl: return "POSCTL";
    case px4::kNavStateAutoLoiter: return "AUTO_LOITER";
    case px4::kNavStateOffboard: return "OFFBOARD";
    case px4::kNavStateAutoLand: return "AUTO_LAND";
    default: return fmt::format("nav_state {}", s);
  }
}

race::RaceEnd race_end(flightsim::FlightsimEnd e) {
  switch (e) {
    case flightsim::FlightsimEnd::Finished: return race::RaceEnd::Finished;
    case flightsim::FlightsimEnd::Crashed: return race::RaceEnd::Crashed;
    case flightsim::FlightsimEnd::Landed: return race::RaceEnd::Landed;
    default: return race::RaceEnd::Timeout;  // time limit, or stopped before the end
  }
}

// What the trajectory picture needs (race_plot.hpp); the planner's state is not known here.
race::RaceResult to_race_result(const flightsim::FlightsimResult& r) {
  race::RaceResult out;
  out.track = r.track;
  out.gate_source = "flightsim (DDS)";
  out.end = race_end(r.end);
  out.reason = r.reason;
  out.gates_in_order = r.gates_in_order;
  out.gates_total = r.gates_total;
  out.laps_done = r.laps_done;
  out.sim_time_s = r.end_time_s;
  out.race_time_s = r.race_time_s;
  out.wall_s = r.wall_s;
  out.crossings = r.crossings;
  for (const flightsim::FlightsimPathSample& s : r.path) {
    race::PathSample p;
    p.t_s = s.t_s;
    p.position = s.position;
    p.yaw = s.yaw;
    p.speed = s.speed;
    p.target = static_cast<planner::TargetState>(std::min<uint8_t>(s.target_state, 3));
    out.path.push_back(p);
  }
  out.events = r.counters.events;
  out.px4 = r.counters.px4;
  return out;
}

nlohmann::json result_json(const flightsim::FlightsimResult& r, const flightsim::FlightsimParams& p) {
  const flightsim::FlightsimCounters& c = r.counters;
  nlohmann::json j;
  j["track"] = r.track;
  j["laps"] = p.laps;
  j["end"] = std::string(flightsim::flightsim_end_name(r.end));
  j["reason"] = r.reason;
  j["gates_in_order"] = r.gates_in_order;
  j["gates_total"] = r.gates_total;
  j["laps_done"] = r.laps_done;
  j["end_time_s"] = r.end_time_s;
  j["sim_time_s"] = r.sim_time_s;
  j["takeoff_s"] = r.takeoff_s ? nlohmann::json(*r.takeoff_s) : nlohmann::json(nullptr);
  j["race_time_s"] = r.race_time_s;
  j["wall_s"] = r.wall_s;
  j["counters"] = {{"steps", c.steps},
                   {"overruns", c.overruns},
                   {"clock_slips", c.clock_slips},
                   {"slipped_s", c.slipped_s},
                   {"events", c.events},
                   {"packets", c.packets},
                   {"packet_events", c.packet_events},
                   {"odometry", c.odometry},
                   {"vehicle_status", c.vehicle_status},
                   {"acks", c.acks},
                   {"race_status", c.race_status},
                   {"publish_failures", c.publish_failures},
                   {"samples_before_start", c.samples_before_start},
                   {"listener_errors", c.listener_errors},
                   {"acks_dropped", c.acks_dropped}};
  j["px4"] = {{"heartbeats", c.px4.heartbeats},
              {"setpoints", c.px4.setpoints},
              {"rejected_setpoints", c.px4.rejected_setpoints},
              {"commands", c.px4.commands},
              {"denied_commands", c.px4.denied_commands},
              {"offboard_losses", c.px4.offboard_losses}};
  nlohmann::json crossings = nlohmann::json::array();
  for (const auto& x : r.crossings) {
    crossings.push_back({{"gate", x.gate}, {"t_s", x.t_s}, {"in_order", x.in_order},
                         {"forward", x.forward}, {"offset_u_m", x.offset_u}, {"offset_v_m", x.offset_v}});
  }
  j["crossings"] = crossings;
  return j;
}

// "0 1 2 3" (gates passed in order), out-of-order or backward crossings marked "(2?)".
std::string gates_text(const std::vector<flightsim::GateCrossing>& crossings) {
  std::string out;
  for (const auto& c : crossings) {
    if (!out.empty()) out += ' ';
    out += c.in_order ? std::to_string(c.gate) : fmt::format("({}?)", c.gate);
  }
  return out.empty() ? "none" : out;
}

void run_flightsim(const FlightsimOptions& o) {
  core::ShutdownSignal shutdown;
  const std::string params_file = params_file_or_default(o.params_file, "flightsim");
  const flightsim::FlightsimParams params = flightsim::load_flightsim_params(params_file, to_overrides(o));

  flightsim::FlightsimNodeOptions options;
  options.participant = participant_options(options.participant, o.node);
  if (o.video && !o.out.empty()) {
    fs::create_directories(o.out);
    options.video = fs::path(o.out) / "race.avi";
  }
  flightsim::FlightsimNode node(params, options);
  const flightsim::Track& track = node.track();
  fmt::print("evrace flightsim: track {} ({} gates, {} lap{}), light {:.0f} %, camera {}x{}, physics "
             "{} ms, time limit {} s{}\n",
             track.name, track.gates.size(), params.laps, params.laps == 1 ? "" : "s",
             100 * params.light, node.resolution().width, node.resolution().height,
             params.physics_dt_s * 1e3, params.time_limit_s,
             params_file.empty() ? std::string() : fmt::format(" ({})", params_file));
  for (const auto& e : node.subscriptions()) {
    fmt::print("  subscribes {} ({}, {})\n", e.topic, e.type, e.profile);
  }
  for (const auto& e : node.publications()) {
    fmt::print("  publishes  {} ({}, {})\n", e.topic, e.type, e.profile);
  }
  fmt::print("  waiting for a controller (heartbeat, offboard, arm); Ctrl-C stops\n");
  std::fflush(stdout);

  node.start();
  const int64_t wall0 = core::monotonic_ns();
  int64_t last_line_ns = wall0;
  uint64_t last_events = 0;
  while (shutdown.wait_for(std::chrono::milliseconds(100))) {
    if (node.finished()) break;
    const int64_t now = core::monotonic_ns();
    if (now - last_line_ns < 1'000'000'000) continue;
    const flightsim::FlightsimStatus s = node.status();
    const double events_per_s =
        static_cast<double>(s.counters.events - last_events) * 1e9 / static_cast<double>(now - last_line_ns);
    last_events = s.counters.events;
    last_line_ns = now;
    if (o.quiet) continue;
    fmt::print("[flightsim {:7.1f} s] {} {} | gates {}/{} | {:4.1f} m/s at ({:.1f}, {:.1f}, {:.1f}) | "
               "{:6.1f} kev/s | overruns {}{}\n",
               s.sim_time_s, nav_state_name(s.nav_state), s.armed ? "armed" : "disarmed",
               s.gates_in_order, s.gates_total, s.speed, s.position.x(), s.position.y(), s.position.z(),
               events_per_s * 1e-3, s.counters.overruns,
               s.end == flightsim::FlightsimEnd::Running
                   ? std::string()
                   : fmt::format(" | {} (lingering)", flightsim::flightsim_end_name(s.end)));
    std::fflush(stdout);
  }
  const bool interrupted = !node.finished();
  node.stop();
  if (const std::exception_ptr e = node.error()) std::rethrow_exception(e);
  const flightsim::FlightsimResult r = node.result();
  const flightsim::FlightsimCounters& c = r.counters;
  fmt::print("{}{}: {} of {} gates in order{}, {} lap{}{}, {:.1f} s sim time ({:.1f} s wall)\n",
             flightsim::flightsim_end_name(r.end), interrupted ? " (Ctrl-C)" : "", r.gates_in_order,
             r.gates_total, r.crossings.empty() ? std::string() : " (passed " + gates_text(r.crossings) + ")", r.laps_done, r.laps_done == 1 ? "" : "s",
             r.race_time_s > 0 ? fmt::format(", race {:.2f} s", r.race_time_s) : std::string(),
             r.end_time_s, r.wall_s);
  if (!r.reason.empty()) fmt::print("  reason: {}\n", r.reason);
  fmt::print("  {} events in {} packets; {} steps, {} overruns, {} clock slips ({:.3f} s); publish "
             "failures {}\n",
             c.events, c.packets, c.steps, c.overruns, c.clock_slips, c.slipped_s, c.publish_failures);
  fmt::print("  PX4: {} heartbeats, {} setpoints ({} rejected), {} commands ({} denied), {} offboard "
             "losses\n",
             c.px4.heartbeats, c.px4.setpoints, c.px4.rejected_setpoints, c.px4.commands,
             c.px4.denied_commands, c.px4.offboard_losses);
  if (!o.out.empty()) {
    const fs::path out(o.out);
    fs::create_directories(out);
    const fs::path json = out / "flightsim.json";
    const fs::path png = out / "trajectory.png";
    {
      std::ofstream f(json);
      f << result_json(r, params).dump(2) << "\n";
      if (!f) throw std::runtime_error(fmt::format("{}: cannot write", json.string()));
    }
    race::write_race_plot(track, to_race_result(r), png);
    fmt::print("  wrote {} and {}\n", json.string(), png.string());
    if (o.video) {
      fmt::print("  wrote {} ({} frames, {} dropped)\n", (out / "race.avi").string(), r.counters.video_frames,
                 r.counters.video_dropped);
    }
  }
  std::fflush(stdout);
  if (r.end != flightsim::FlightsimEnd::Finished && !o.any_end_ok) throw CLI::RuntimeError(kExitRaceNotFinished);
}

}  // namespace

void register_flightsim(CLI::App& app) {
  auto o = std::make_shared<FlightsimOptions>();
  CLI::App* cmd = app.add_subcommand(
      "flightsim",
      "Simulated PX4 drone, room and event camera as a real-time DDS participant: /fmu/in/* "
      "offboard control in; /fmu/out/*, /flightsim/odometry, /flightsim/race_status and "
      "/event_camera/events out. Runs until the race finishes or crashes, the time limit, a "
      "landing after flight, or Ctrl-C. Exit code 0: race finished; 3: crashed, timed out, "
      "landed or stopped before the finish (0 with --any-end-ok); 1: error");
  cmd->add_option("--params", o->params_file,
                  "Parameter file (ROS 2 layout, node 'flightsim'); default params/flightsim.yaml if present");
  cmd->add_option("-p,--param", o->overrides, "Override a parameter: key:=value (repeatable)");
  cmd->add_option("--track", o->track, "Track: 'paper' (4 gates, different heights) or 'random:SEED[:GATES]'");
  cmd->add_option("--laps", o->laps, "Laps")->check(CLI::Range(1, 100));
  cmd->add_option("--light", o->light, "Light level (1 = 100 %)")->check(CLI::Range(0.01, 2.0));
  cmd->add_option("-o,--out", o->out,
                  "Output folder for trajectory.png and flightsim.json (\"\" = write nothing)")
      ->capture_default_str();
  add_node_cli(*cmd, o->node);
  cmd->add_flag("--quiet", o->quiet, "No per-second status lines");
  cmd->add_flag("--video", o->video,
                "Also write OUT/race.avi: the event frames with the detector's boxes, the planner's "
                "target and the truth (15 fps of sim time, MJPG)");
  cmd->add_flag("--any-end-ok", o->any_end_ok,
                "Exit 0 whenever the race ran to an end, finished or not (a demo reports the outcome; "
                "a test wants the finish)");
  cmd->callback([o] { run_flightsim(*o); });
}

}  // namespace evrace::tools
