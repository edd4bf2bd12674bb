// `evrace race`: one simulated race in lockstep sim time, in one process (flight simulator and
// the stack's libraries, no DDS): deterministic, as fast as the CPU allows. Writes the summary
// (race.json) and the trajectory picture (trajectory.png, top and side views like the paper's
// Fig. 6) to --out.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <unistd.h>

#include <fmt/core.h>

#include "commands.hpp"
#include "evrace/controller/controller_params.hpp"
#include "evrace/flightsim/flight_camera.hpp"
#include "evrace/race/race_capture.hpp"
#include "evrace/race/race_plot.hpp"
#include "race_setup.hpp"

namespace evrace::tools {

namespace {

struct RaceOptions {
  GateSourceChoice source;
  std::string track = "paper";
  int laps = 1;
  std::optional<double> speed;  // unset: the controller params' v_long (1 m/s)
  double light = 1.0;
  double time_limit_s = 120;
  double latency_ms = 10;
  std::string controller_params;
  std::vector<std::string> controller_overrides;
  std::string out = "evrace_race";
  std::string capture;
  bool gate_map = false;
  double map_noise_m = 0.0;
  bool quiet = false;
};

void run(const RaceOptions& o) {
  race::RaceConfig config;
  config.track = flightsim::track_by_name(o.track);
  config.laps = o.laps;
  config.time_limit_s = o.time_limit_s;
  config.timing.latency_s = o.latency_ms * 1e-3;
  config.gate_map = o.gate_map;
  config.map_noise_m = o.map_noise_m;
  config.camera = flightsim::flight_camera_config(o.light);
  if (!o.controller_params.empty() || !o.controller_overrides.empty()) {
    config.control = controller::load_controller_params(o.controller_params, o.controller_overrides);
  }
  if (o.speed) config.control.v_long = *o.speed;
  GateSourceFactory factory(o.source);
  const std::unique_ptr<race::GateSource> gates = factory.make();
  fmt::print("race: track {} ({} gates, {} lap{}), {} m/s, light {:.0f} %\n  gates from {}\n",
             config.track.name, config.track.gates.size(), o.laps, o.laps == 1 ? "" : "s", config.control.v_long,
             100 * o.light, factory.description());
  const bool tty = !o.quiet && isatty(fileno(stderr));
  std::unique_ptr<race::BagCapture> capture;
  if (!o.capture.empty()) capture = std::make_unique<race::BagCapture>(o.capture);
  const race::RaceResult r = race::run_race(
      config, *gates,
      [&](const race::RaceStatusLine& s) {
        if (!tty) return;
        fmt::print(stderr, "\r  t {:6.1f} s  {:<8} gate {}/{}  {:4.1f} m/s  {:5.1f} windows/s ", s.t_s,
                   controller::phase_name(s.phase), s.gates_passed, s.gates_total, s.speed, s.windows_per_s);
      },
      capture.get());
  if (capture) {
    capture->close();
    fmt::print("  capture: {} ({} messages: detections, PX4 inputs and the stack's /fmu/in/* outputs)\n",
               o.capture, capture->messages());
  }
  if (tty) fmt::print(stderr, "\n");
  const std::filesystem::path out(o.out);
  std::filesystem::create_directories(out);
  {
    std::ofstream f(out / "race.json");
    f << race_json(r).dump(2) << "\n";
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", (out / "race.json").string()));
  }
  race::write_race_plot(config.track, r, out / "trajectory.png");
  fmt::print("{}: {} of {} gates in order, {} lap{}, {:.1f} s sim time{}{} ({:.1f} s wall)\n",
             race::race_end_name(r.end), r.gates_in_order, r.gates_total, r.laps_done,
             r.laps_done == 1 ? "" : "s", r.sim_time_s,
             r.race_time_s > 0 ? fmt::format(", race {:.1f} s", r.race_time_s) : std::string(),
             r.reason.empty() ? std::string() : fmt::format(" ({})", r.reason), r.wall_s);
  fmt::print("  {} events, {} windows ({} run, {} skipped by the detector's latency), target in {}\n",
             r.events, r.windows, r.windows_run, r.windows_skipped, r.windows_with_target);
  fmt::print("  wrote {} and {}\n", (out / "race.json").string(), (out / "trajectory.png").string());
}

}  // namespace

void register_race(CLI::App& app) {
  auto o = std::make_shared<RaceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "race", "Fly one simulated race in lockstep sim time (flight simulator + detector + planner + "
              "controller in one process, deterministic); writes race.json and trajectory.png");
  cmd->add_option("--track", o->track, "Track: 'paper' (4 gates, different heights) or 'random:SEED[:GATES]'")
      ->capture_default_str();
  cmd->add_option("--gates", o->source.gates, "Where boxes come from: 'detector' (the model) or 'oracle' (truth)")
      ->check(CLI::IsMember({"detector", "oracle"}))->capture_default_str();
  cmd->add_option("--model", o->source.model, "Model file (.evnn; default: the shipped models/gate_detector.evnn)");
  cmd->add_option("--threads", o->source.threads, "Detector threads")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--laps", o->laps, "Laps")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--speed", o->speed, "Forward speed v_long [m/s] (default: the controller's, 1 as in the paper)")
      ->check(CLI::Range(0.1, 10.0));
  cmd->add_option("--light", o->light, "Light level (1 = 100 %)")->check(CLI::Range(0.01, 2.0))->capture_default_str();
  cmd->add_option("--time-limit-s", o->time_limit_s, "Sim-time limit [s]")->check(CLI::Range(1.0, 3600.0))->capture_default_str();
  cmd->add_option("--detector-latency-ms", o->latency_ms, "Modelled detector latency per window [ms]")
      ->check(CLI::Range(0.0, 5000.0))->capture_default_str();
  cmd->add_option("--controller-params", o->controller_params, "Controller params file (params/controller.yaml)");
  cmd->add_option("-p,--param", o->controller_overrides, "Controller override key:=value (repeatable)");
  cmd->add_flag("--gate-map", o->gate_map,
                 "Map-aided planner (beyond the paper): the planner is given the track's gate map");
  cmd->add_option("--map-noise-m", o->map_noise_m, "With --gate-map: the map's error, Gaussian per axis [m]")
      ->check(CLI::Range(0.0, 5.0))->capture_default_str();
  cmd->add_option("-o,--out", o->out, "Output folder")->capture_default_str();
  cmd->add_option("--capture", o->capture,
                  "Also write the stack's inputs and outputs as a rosbag2 MCAP folder (must not exist; "
                  "replayed by tests/race's golden test)");
  cmd->add_flag("-q,--quiet", o->quiet, "No status line");
  cmd->callback([o] { run(*o); });
}

}  // namespace evrace::tools
