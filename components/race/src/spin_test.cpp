#include "evrace/race/spin_test.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numbers>
#include <stdexcept>

#include "evrace/flightsim/flight_camera.hpp"
#include "evrace/sim/pose.hpp"

namespace evrace::race {

namespace {

int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }

// Half the angle the gate's outer frame spans seen square-on from `distance` [rad].
double gate_half_angle(const sim::Gate& gate, double distance) {
  return std::atan(0.5 * gate.outer_m() / distance);
}

void check_config(const SpinConfig& c) {
  auto bad = [](const char* name, double v) {
    throw std::invalid_argument(fmt::format("spin test {} = {} is out of range", name, v));
  };
  if (!(std::fabs(c.yaw_rate) >= 0.05 && std::fabs(c.yaw_rate) <= 20)) bad("yaw_rate (|rate| 0.05..20 rad/s)", c.yaw_rate);
  if (!(c.light >= 0.01 && c.light <= 2)) bad("light (0.01..2)", c.light);
  if (!(c.distance_m >= 1 && c.distance_m <= 7)) bad("distance_m (1..7 m)", c.distance_m);
  if (!(c.height_m >= 1 && c.height_m <= 3)) bad("height_m (1..3 m)", c.height_m);
  if (c.presentations < 1 || c.presentations > 10000) bad("presentations (1..10000)", c.presentations);
  if (c.window_events < 1) bad("window_events", static_cast<double>(c.window_events));
  if (!(c.time_limit_s >= 0 && c.time_limit_s <= 1e5)) bad("time_limit_s (0..1e5 s, 0 = auto)", c.time_limit_s);
  if (!(c.pose_dt_s >= 1e-4 && c.pose_dt_s <= 0.01)) bad("pose_dt_s (1e-4..0.01 s)", c.pose_dt_s);
  // The whole frame must fit the view at that distance, else no window ever counts.
  const double half = gate_half_angle(sim::Gate{}, c.distance_m);
  const double half_fov = 0.5 * deg_to_rad(std::min(c.camera.camera.hfov_deg, c.camera.camera.vfov_deg));
  if (!(half < half_fov - 0.02)) {
    throw std::invalid_argument(fmt::format(
        "spin test distance_m = {}: the gate ({:.1f} deg) does not fit entirely into the {} x {} deg view",
        c.distance_m, 2 * half * 180 / std::numbers::pi, c.camera.camera.hfov_deg, c.camera.camera.vfov_deg));
  }
}

bool entirely_inside(const planner::GateBox& b, events::Resolution image) {
  const double m = kSpinEdgeMarginPx;
  return b.w >= kSpinMinTruthWidthPx && b.cx - b.w / 2 >= m && b.cy - b.h / 2 >= m &&
         b.cx + b.w / 2 <= image.width - m && b.cy + b.h / 2 <= image.height - m;
}

}  // namespace

SpinConfig::SpinConfig() : camera(flightsim::flight_camera_config()) {}

flightsim::Track spin_track(const SpinConfig& config) {
  flightsim::Track t;
  t.name = fmt::format("spin:{}m", config.distance_m);
  // Drone and gate centred in the room along x; the gate's normal points at the drone.
  const double cx = 0.5 * t.room.length_m, cy = 0.5 * t.room.width_m;
  sim::Gate g;
  g.centre = Eigen::Vector3d(cx + 0.5 * config.distance_m, cy, config.height_m);
  g.yaw = std::numbers::pi;
  t.gates = {g};
  t.start = Eigen::Vector3d(cx - 0.5 * config.distance_m, cy, 0);
  t.start_yaw = 0;  // facing the gate
  return t;
}

SpinResult run_spin_test(const SpinConfig& config, GateSource& gates, const SpinProgress& progress) {
  check_config(config);
  const auto wall0 = std::chrono::steady_clock::now();

  const flightsim::Track track = spin_track(config);
  sim::SimConfig camera_config = config.camera;
  camera_config.scene.lights.level = config.light;
  camera_config.seed = config.seed;
  flightsim::FlightCamera camera(track, camera_config);
  const events::Resolution image = camera.resolution();

  // Start with the gate just outside the view on the side it enters from (a left turn moves the
  // image to the right: the gate enters at the left edge), 0.1 rad before its first corner shows.
  const Eigen::Vector3d hover(track.start.x(), track.start.y(), config.height_m);
  const double bearing = track.start_yaw;
  const double lead = 0.5 * deg_to_rad(camera_config.camera.hfov_deg) +
                      gate_half_angle(track.gates.front(), config.distance_m) + 0.1;
  const double yaw0 = bearing - (config.yaw_rate > 0 ? lead : -lead);
  auto yaw_at = [&](double t_s) { return yaw0 + config.yaw_rate * t_s; };
  auto pose_at = [&](double t_s) { return sim::pose_from_ypr(hover, yaw_at(t_s), 0, 0); };

  SpinResult result;
  result.gate_source = gates.name();
  result.yaw_rate = config.yaw_rate;
  result.light = config.light;
  const double turn_s = 2 * std::numbers::pi / std::fabs(config.yaw_rate);
  result.time_limit_s = config.time_limit_s > 0 ? config.time_limit_s : (config.presentations + 1) * turn_s + 2.0;

  detector::WindowAssembler assembler(config.window_events, to_ns(0.1));
  OracleGates reference;  // the window truth, taken as the oracle takes it
  const int64_t label_period_ns = to_ns(1.0 / camera_config.sampling.label_rate_hz);
  const int64_t dt_ns = to_ns(config.pose_dt_s);
  const int64_t lookahead_ns = camera.lookahead_ns();
  const int64_t limit_ns = to_ns(result.time_limit_s);

  std::vector<events::Event> events;
  std::vector<events::Box> truth;
  std::vector<detector::WindowJob> jobs;
  std::deque<detector::WindowJob> waiting;  // complete windows whose next label tick is not out yet
  bool open = false;           // a presentation is going on
  bool seen_out_of_view = false;  // a run that began with the very first window is not whole
  SpinPresentation current;
  double width_sum = 0;
  bool done = false;

  auto judge = [&](const detector::WindowJob& w) {
    const std::vector<planner::GateBox> boxes = gates.detect(w);
    result.detected_boxes += boxes.size();
    const std::vector<planner::GateBox> truth_boxes = reference.detect(w);
    const double mid_s = 0.5 * static_cast<double>(w.first_t_ns + w.last_t_ns) * 1e-9;
    if (truth_boxes.empty()) {
      ++result.windows_without_gate;
      if (!boxes.empty()) ++result.false_windows;
    }
    const bool in_view = !truth_boxes.empty() && entirely_inside(truth_boxes.front(), image);
    if (!in_view) {
      seen_out_of_view = true;
      if (open) {
        open = false;
        current.mean_width_px = width_sum / static_cast<double>(current.windows);
        result.details.push_back(current);
        ++result.presentations;
        if (current.detected) ++result.detected;
        if (progress) progress(result.presentations, mid_s);
        if (result.presentations >= config.presentations) done = true;
      }
      return;
    }
    if (!seen_out_of_view) return;
    if (!open) {
      open = true;
      current = SpinPresentation{};
      current.index = result.presentations;
      current.start_s = mid_s;
      current.yaw_start = yaw_at(mid_s);
      width_sum = 0;
    }
    const planner::GateBox& gate = truth_boxes.front();
    ++result.windows_in_view;
    ++current.windows;
    current.end_s = mid_s;
    width_sum += gate.w;
    double best = 0;
    for (const planner::GateBox& b : boxes) best = std::max(best, planner::iou(b, gate));
    current.best_iou = std::max(current.best_iou, best);
    if (best >= kSpinMinIoU) {
      ++current.hit_windows;
      ++result.hit_windows;
      if (!current.detected) current.first_hit_s = mid_s;
      current.detected = true;
    }
  };

  camera.add_pose(0.0, pose_at(0.0));
  int64_t t = 0, camera_ns = 0;
  while (!done && camera_ns < limit_ns) {
    t += dt_ns;
    camera.add_pose(static_cast<double>(t) * 1e-9, pose_at(static_cast<double>(t) * 1e-9));
    if (t - lookahead_ns <= camera_ns) continue;
    camera_ns = t - lookahead_ns;
    events.clear();
    truth.clear();
    camera.run_until(camera_ns, events, truth);
    result.events += events.size();
    gates.add_truth(truth);
    reference.add_truth(truth);
    jobs.clear();
    assembler.push(events, image, 0, jobs);
    for (auto& job : jobs) waiting.push_back(std::move(job));
    // A window's truth interpolates the ticks around its middle: judge it once the tick after its
    // end is out (ticks <= camera_ns are delivered).
    while (!done && !waiting.empty() && waiting.front().last_t_ns + label_period_ns <= camera_ns) {
      ++result.windows;
      judge(waiting.front());
      waiting.pop_front();
    }
  }
  result.time_limit_reached = !done;
  result.sim_time_s = static_cast<double>(camera_ns) * 1e-9;
  result.success_rate = result.presentations > 0
                            ? static_cast<double>(result.detected) / result.presentations : 0.0;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (progress && result.time_limit_reached) progress(result.presentations, result.sim_time_s);
  return result;
}

}  // namespace evrace::race
