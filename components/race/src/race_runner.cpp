#include "evrace/race/race_runner.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "evrace/flightsim/flight_camera.hpp"
#include "evrace/flightsim/px4_emulator.hpp"
#include "evrace/race/race_capture.hpp"
#include "evrace/race/race_stack.hpp"

namespace evrace::race {

namespace {

using controller::FlightPhase;

int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
uint64_t to_us(int64_t ns) { return static_cast<uint64_t>(ns / 1000); }

void check_config(const RaceConfig& c) {
  auto bad = [](const char* name, double v) {
    throw std::invalid_argument(fmt::format("race {} = {} is out of range", name, v));
  };
  if (c.laps < 1) bad("laps", c.laps);
  if (!(c.time_limit_s > 0)) bad("time_limit_s", c.time_limit_s);
  if (!(c.physics_dt_s > 0 && c.physics_dt_s <= 0.02)) bad("physics_dt_s", c.physics_dt_s);
  if (!(c.control_rate_hz >= 10 && c.control_rate_hz <= 1000)) {
    bad("control_rate_hz (10..1000: PX4 needs the heartbeat at > 2 Hz)", c.control_rate_hz);
  }
  if (c.window_events < 1) bad("window_events", static_cast<double>(c.window_events));
  if (!(c.path_sample_hz > 0)) bad("path_sample_hz", c.path_sample_hz);
  if (!(c.hold_distance_m >= 0 && c.hold_distance_m <= 50)) bad("hold_distance_m", c.hold_distance_m);
  if (!(c.control.v_long > 0)) bad("control.v_long", c.control.v_long);
  if (!(c.timing.latency_s >= 0 && c.timing.latency_s < 10)) bad("timing.latency_s", c.timing.latency_s);
}

}  // namespace

StackConfig race_stack_config(const RaceConfig& config) {
  const uint32_t width = config.camera.camera.width, height = config.camera.camera.height;
  StackConfig s;
  s.planner = config.planner;
  s.planner.gate_count = static_cast<uint32_t>(config.track.gates.size());
  s.planner.laps = static_cast<uint32_t>(config.laps);
  s.planner.image_width = width;
  s.planner.image_height = height;
  s.planner.hold_s = config.hold_distance_m / config.control.v_long;
  s.control = config.control;
  s.control.image_width = width;
  s.control.image_height = height;
  s.link = config.link;
  s.land_after_finish = config.land_after_finish;
  s.planner.camera_hfov_deg = config.camera.camera.hfov_deg;
  s.planner.camera_vfov_deg = config.camera.camera.vfov_deg;
  if (!config.track.gates.empty()) s.planner.gate_frame_m = config.track.gates.front().frame_m;
  if (config.gate_map) s.gate_map = track_gate_map(config.track, config.map_noise_m, config.map_noise_seed);
  return s;
}

planner::GateMap track_gate_map(const flightsim::Track& track, double noise_m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  planner::GateMap map;
  for (const sim::Gate& gate : track.gates) {
    const Eigen::Vector3d ned = flightsim::enu_to_ned(gate.centre);
    planner::MappedGate m;
    m.north = ned.x() + noise_m * normal(rng);
    m.east = ned.y() + noise_m * normal(rng);
    m.down = ned.z() + noise_m * normal(rng);
    m.yaw = planner::wrap_angle(flightsim::enu_yaw_to_ned(gate.yaw) + 0.2 * noise_m * normal(rng));
    m.inner_m = gate.inner_m;
    map.gates.push_back(m);
  }
  return map;
}

RaceConfig::RaceConfig() : track(flightsim::paper_track()), camera(flightsim::flight_camera_config()) {}

std::string_view race_end_name(RaceEnd end) {
  switch (end) {
    case RaceEnd::Finished: return "finished";
    case RaceEnd::Crashed: return "crashed";
    case RaceEnd::Timeout: return "timeout";
    case RaceEnd::Landed: return "landed";
  }
  return "?";
}

RaceResult run_race(const RaceConfig& config, GateSource& gates, const RaceProgress& progress,
                    RaceCapture* capture) {
  check_config(config);
  const auto wall0 = std::chrono::steady_clock::now();
  const flightsim::Track& track = config.track;

  flightsim::MulticopterState start;
  start.position = track.start;
  start.yaw = track.start_yaw;
  flightsim::Multicopter copter(config.vehicle, start);
  flightsim::Px4Emulator px4(config.px4);
  flightsim::RefereeParams referee_params = config.referee;
  referee_params.laps = config.laps;
  flightsim::Referee referee(track, referee_params);
  flightsim::FlightCamera camera(track, config.camera);

  const StackConfig stack_config = race_stack_config(config);
  if (stack_config.planner.image_width != camera.resolution().width ||
      stack_config.planner.image_height != camera.resolution().height) {
    throw std::logic_error("race: the camera's resolution is not the configured one");
  }
  RaceStack stack(stack_config);
  detector::WindowAssembler assembler(config.window_events, to_ns(0.1));
  TimedDetector detector(gates, config.timing);

  RaceResult result;
  result.track = track.name;
  result.gate_source = gates.name();
  result.gates_total = static_cast<int>(track.gates.size()) * config.laps;

  const int64_t dt_ns = to_ns(config.physics_dt_s);
  const int64_t control_period_ns = to_ns(1.0 / config.control_rate_hz);
  const int64_t path_period_ns = to_ns(1.0 / config.path_sample_hz);
  const int64_t lookahead_ns = camera.lookahead_ns();
  const int64_t limit_ns = to_ns(config.time_limit_s);
  int64_t next_control_ns = 0, next_path_ns = 0, camera_ns = 0;
  std::optional<int64_t> racing_since_ns;
  planner::TargetState target_state = planner::TargetState::Searching;
  std::vector<events::Event> events;
  std::vector<events::Box> truth;
  std::vector<detector::WindowJob> jobs;
  uint64_t windows_last_second = 0;
  int64_t rate_window_start_ns = 0;
  double windows_per_s = 0;

  camera.add_pose(0.0, copter.pose());
  stack.start(0);
  int64_t t = 0;
  for (; t < limit_ns; ) {
    // Control tick: what PX4 reports, the law, the link's messages to PX4.
    if (t >= next_control_ns) {
      next_control_ns += control_period_ns;
      const uint64_t now_us = to_us(t);
      const core::px4::VehicleOdometry odometry =
          flightsim::odometry_message(copter.state(), copter.pose(), now_us);
      const core::px4::VehicleStatus status = px4.status(now_us);
      if (stack.phase() == FlightPhase::Racing && !racing_since_ns) racing_since_ns = t;
      const controller::OffboardOutputs out = stack.tick(t, odometry, status);
      if (capture) capture->on_tick(t, odometry, status, out);
      px4.on_offboard_control_mode(out.heartbeat, now_us);
      px4.on_trajectory_setpoint(out.setpoint, now_us);
      for (const auto& cmd : out.commands) px4.on_vehicle_command(cmd, now_us, copter.state().on_ground);
    }

    // Physics.
    const Eigen::Vector3d before = copter.state().position;
    copter.step(config.physics_dt_s, px4.update(to_us(t), copter.state()));
    t += dt_ns;
    camera.add_pose(static_cast<double>(t) * 1e-9, copter.pose());
    referee.update(static_cast<double>(t) * 1e-9, before, copter.state().position,
                   stack.phase() == FlightPhase::Racing);

    // Camera (behind by the lookahead), windows, detector, planner, controller inputs.
    if (t - lookahead_ns > camera_ns) {
      camera_ns = t - lookahead_ns;
      events.clear();
      truth.clear();
      camera.run_until(camera_ns, events, truth);
      result.events += events.size();
      gates.add_truth(truth);
      jobs.clear();
      assembler.push(events, camera.resolution(), 0, jobs);
      for (auto& job : jobs) detector.window_completed(std::move(job));
    }
    for (const TimedDetector::Result& r : detector.advance(t)) {
      ++windows_last_second;
      if (capture) capture->on_detections(t, r.window_last_ns, r.boxes);
      const planner::TargetDecision d = stack.on_detections(t, r.window_last_ns, r.boxes);
      target_state = d.state;
      result.decisions.push_back({static_cast<double>(t) * 1e-9,
                                  static_cast<double>(r.window_last_ns) * 1e-9, d.state, d.target,
                                  d.detection_count});
      if (d.state == planner::TargetState::Tracking) ++result.windows_with_target;
    }
    if (t - rate_window_start_ns >= 1'000'000'000) {
      windows_per_s = static_cast<double>(windows_last_second) * 1e9 /
                      static_cast<double>(t - rate_window_start_ns);
      windows_last_second = 0;
      rate_window_start_ns = t;
    }

    if (t >= next_path_ns) {
      next_path_ns += path_period_ns;
      PathSample s;
      s.t_s = static_cast<double>(t) * 1e-9;
      s.position = copter.state().position;
      s.yaw = copter.state().yaw;
      s.speed = copter.state().velocity.norm();
      s.phase = stack.phase();
      s.target = target_state;
      s.mode = stack.setpoint().mode;
      result.path.push_back(s);
      if (progress) {
        progress({s.t_s, referee.gates_in_order(), result.gates_total, s.speed, windows_per_s,
                  stack.phase()});
      }
    }

    if (referee.outcome() == flightsim::RaceOutcome::Crashed) break;
    if (referee.outcome() == flightsim::RaceOutcome::Finished) {
      if (!config.land_after_finish) break;
      if (stack.phase() == FlightPhase::Racing) stack.land(t);
    }
    if (stack.phase() == FlightPhase::Landed) break;
  }

  switch (referee.outcome()) {
    case flightsim::RaceOutcome::Crashed:
      result.end = RaceEnd::Crashed;
      result.reason = referee.crash_reason();
      break;
    case flightsim::RaceOutcome::Finished:
      result.end = RaceEnd::Finished;
      result.reason.clear();
      break;
    case flightsim::RaceOutcome::Flying:
      result.end = stack.phase() == FlightPhase::Landed ? RaceEnd::Landed : RaceEnd::Timeout;
      if (result.end == RaceEnd::Timeout) {
        result.reason = fmt::format("time limit {} s", config.time_limit_s);
      }
      break;
  }
  result.gates_in_order = referee.gates_in_order();
  result.laps_done = referee.laps_done();
  result.crossings = referee.crossings();
  result.sim_time_s = static_cast<double>(t) * 1e-9;
  if (referee.finish_time_s() && racing_since_ns) {
    result.race_time_s = *referee.finish_time_s() - static_cast<double>(*racing_since_ns) * 1e-9;
  }
  result.windows = assembler.counters().windows;
  result.windows_run = detector.windows_run();
  result.windows_skipped = detector.windows_skipped();
  result.planner = stack.planner().counters();
  result.control = stack.control().counters();
  result.px4 = px4.counters();
  result.planner_gates_passed = stack.planner().last().gates_passed;
  if (result.end == RaceEnd::Landed && result.reason.empty()) result.reason = stack.failsafe_reason();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace evrace::race
