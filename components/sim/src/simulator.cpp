#include "evrace/sim/simulator.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "evrace/events/files.hpp"

namespace evrace::sim {

namespace {

void check(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi)) {
    throw std::invalid_argument(
        fmt::format("simulator {} = {} is out of range [{}, {}]", name, value, lo, hi));
  }
}

// The first of time-ordered events later than t_ns.
std::vector<events::Event>::iterator first_after(std::vector<events::Event>& ev, int64_t t_ns) {
  return std::upper_bound(ev.begin(), ev.end(), t_ns,
                          [](int64_t t, const events::Event& e) { return t < e.t_ns; });
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void validate(const SimConfig& c) {
  check(c.camera.width, 16, 4096, "camera.width");
  check(c.camera.height, 16, 4096, "camera.height");
  check(c.camera.hfov_deg, 1, 179, "camera.hfov_deg");
  check(c.camera.vfov_deg, 1, 179, "camera.vfov_deg");
  check(c.camera.uptilt_deg, -60, 60, "camera.uptilt_deg");
  check(c.camera.near_m, 0.001, 1, "camera.near_m");
  check(c.render.aa_grid, 1, 8, "render.aa_grid");
  validate(c.events);
  check(c.labels.min_box_px, 0, 4096, "labels.min_box_px");
  check(c.labels.min_visible_fraction, 0, 1, "labels.min_visible_fraction");
  check(c.sampling.flow_px_per_sample, 0, 16, "sampling.flow_px_per_sample");
  check(c.sampling.change_fraction, 0.01, 4, "sampling.change_fraction");
  check(c.sampling.min_rate_hz, 1, 1e6, "sampling.min_rate_hz");
  check(c.sampling.max_rate_hz, c.sampling.min_rate_hz, 1e6, "sampling.max_rate_hz");
  check(c.sampling.label_rate_hz, 1, 1e4, "sampling.label_rate_hz");
  check(c.scene.lights.level, 0, 100, "scene.lights.level");
  check(c.scene.lights.flicker_hz, 0, 1e4, "scene.lights.flicker_hz");
  check(c.scene.lights.flicker_depth, 0, 1, "scene.lights.flicker_depth");
  check(c.scene.white_dn, 0.01, 1e5, "scene.white_dn");
  check(c.trajectory.spin_rate_radps, -20, 20, "trajectory.spin_rate_radps");
  check(c.trajectory.race_speed_mps, 0.1, 50, "trajectory.race_speed_mps");
}

Scene build_scene(const SceneConfig& config, uint64_t seed) {
  std::vector<Gate> gates = random_gate_layout(config.room, config.layout, seed * 3 + 1);
  if (config.gates_moved) {
    gates = move_gates(gates, config.room, config.layout, config.move_shift_m, config.move_yaw_rad,
                       seed * 3 + 2);
  }
  Scene s = make_scene(config.room, config.lights, gates);
  s.white_dn = config.white_dn;
  return s;
}

std::unique_ptr<Trajectory> build_trajectory(const TrajectoryConfig& config, const Scene& scene,
                                             uint64_t seed) {
  switch (config.kind) {
    case TrajectoryKind::Spin: {
      const Eigen::Vector3d centre(0.5 * scene.room.length_m, 0.5 * scene.room.width_m,
                                   config.spin_height_m);
      return std::make_unique<SpinInPlace>(centre, 0.0, config.spin_rate_radps);
    }
    case TrajectoryKind::RaceLine:
      return std::make_unique<KeyframePath>(race_line(scene.gates, config.race_speed_mps));
    case TrajectoryKind::Random:
      break;
  }
  return std::make_unique<KeyframePath>(random_path(scene.room, config.random, seed * 3 + 3));
}

PinholeCamera build_camera(const CameraConfig& config) {
  PinholeCamera c =
      PinholeCamera::from_fov(config.width, config.height, config.hfov_deg, config.vfov_deg);
  c.near_m = config.near_m;
  return c;
}

namespace {
RenderConfig render_config(const SimConfig& c) {
  RenderConfig r = c.render;
  r.camera_uptilt_rad = c.camera.uptilt_deg * std::numbers::pi / 180.0;
  return r;
}
}  // namespace

Simulator::Simulator(Scene scene, std::shared_ptr<const Trajectory> trajectory,
                     const SimConfig& config)
    : config_((validate(config), config)),
      scene_(std::move(scene)),
      trajectory_(std::move(trajectory)),
      camera_(build_camera(config.camera)),
      renderer_(camera_, render_config(config)),
      model_(camera_.width, camera_.height, config.events, config.seed) {
  if (!trajectory_) throw std::invalid_argument("simulator: no trajectory");
  render_at(0);
  model_.reset(frame_.intensity.data(), 0);
  dt_ns_ = static_cast<int64_t>(std::llround(1e9 / config_.sampling.max_rate_hz));
}

Simulator::Simulator(const SimConfig& config)
    : Simulator(build_scene(config.scene, config.seed),
                build_trajectory(config.trajectory, build_scene(config.scene, config.seed),
                                 config.seed),
                config) {}

void Simulator::render_at(int64_t t_ns) {
  const auto t0 = std::chrono::steady_clock::now();
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  renderer_.render(scene_, trajectory_->pose_at(t_s), t_s, frame_);
  stats_.render_s += seconds_since(t0);
  ++stats_.samples;
}

void Simulator::label_at(int64_t t_ns, std::vector<events::Box>& boxes) {
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  const Pose pose = trajectory_->pose_at(t_s);
  // A tick on a sample uses its render; any other tick a visibility pass of its own (the gate
  // counts the labels need are the same either way).
  const Frame* frame = &frame_;
  if (t_ns != model_.time_ns()) {
    const auto t0 = std::chrono::steady_clock::now();
    renderer_.render_visibility(scene_, pose, t_s, label_frame_);
    stats_.render_s += seconds_since(t0);
    ++stats_.label_renders;
    frame = &label_frame_;
  }
  const CameraPose cam = camera_pose(pose, render_config(config_).camera_uptilt_rad);
  const auto b = label_gates(scene_, camera_, cam, frame, static_cast<uint64_t>(t_ns / 1000),
                             config_.labels);
  boxes.insert(boxes.end(), b.begin(), b.end());
  stats_.boxes += b.size();
  ++stats_.labels;
}

double Simulator::flow_bound_pxps(int64_t t_ns) const {
  // Velocities by a central difference of the trajectory (1 ms), in the camera frame.
  constexpr double h = 1e-3;
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  const double uptilt = render_config(config_).camera_uptilt_rad;
  const CameraPose a = camera_pose(trajectory_->pose_at(std::max(0.0, t_s - h)), uptilt);
  const CameraPose b = camera_pose(trajectory_->pose_at(t_s + h), uptilt);
  const double span = t_s + h - std::max(0.0, t_s - h);
  const Eigen::Vector3d v = a.rotation.transpose() * (b.centre - a.centre) / span;
  const Eigen::AngleAxisd turn(a.rotation.transpose() * b.rotation);
  const Eigen::Vector3d w = turn.axis() * (turn.angle() / span);
  // Optic flow of a static point at normalised image position (x, y), inverse depth rho:
  //   du = (x vz - vx) rho + x y wx - (1 + x^2) wy + y wz
  //   dv = (y vz - vy) rho + (1 + y^2) wx - x y wy - x wz      (times the focal length)
  // The largest magnitude over a grid of pixels with their rendered depth (every 3rd pixel:
  // the flow is smooth within a surface).
  const auto W = static_cast<int>(camera_.width), H = static_cast<int>(camera_.height);
  const float* rho = frame_.inverse_depth.data();
  const bool have_depth = frame_.inverse_depth.size() == static_cast<size_t>(W) * H;
  double best = 0;
  for (int r = 1; r < H; r += 3) {
    const double y = (r + 0.5 - camera_.cy) / camera_.fy;
    for (int c = 1; c < W; c += 3) {
      const double x = (c + 0.5 - camera_.cx) / camera_.fx;
      const double p = have_depth ? rho[static_cast<size_t>(r) * W + c] : frame_.max_inverse_depth;
      const double du = (x * v.z() - v.x()) * p + x * y * w.x() - (1 + x * x) * w.y() + y * w.z();
      const double dv = (y * v.z() - v.y()) * p + (1 + y * y) * w.x() - x * y * w.y() - x * w.z();
      best = std::max(best, du * du * camera_.fx * camera_.fx + dv * dv * camera_.fy * camera_.fy);
    }
  }
  return std::sqrt(best);
}

void Simulator::label_ticks_up_to(int64_t t_ns, std::vector<events::Box>& boxes) {
  const auto label_period_ns =
      static_cast<int64_t>(std::llround(1e9 / config_.sampling.label_rate_hz));
  while (next_label_ns_ <= t_ns) {
    label_at(next_label_ns_, boxes);
    next_label_ns_ += label_period_ns;
  }
}

void Simulator::run_until(int64_t t_end_ns, std::vector<events::Event>& events,
                          std::vector<events::Box>& boxes) {
  const auto min_dt_ns = static_cast<int64_t>(std::llround(1e9 / config_.sampling.max_rate_hz));
  const auto max_dt_ns = static_cast<int64_t>(std::llround(1e9 / config_.sampling.min_rate_hz));
  const double target_change = config_.sampling.change_fraction *
                               std::min(config_.events.threshold_on, config_.events.threshold_off);
  // Events the last step made past the previous end (time ordered).
  const auto due = first_after(pending_, t_end_ns);
  events.insert(events.end(), pending_.begin(), due);
  pending_.erase(pending_.begin(), due);
  // The samples do not stop at t_end_ns: the last one may pass it and keep its later events for
  // the next call, so that the events do not depend on how the run is cut into calls.
  while (model_.time_ns() < t_end_ns) {
    const int64_t t = model_.time_ns() + dt_ns_;
    render_at(t);
    const auto t0 = std::chrono::steady_clock::now();
    const int64_t step_ns = t - model_.time_ns();
    step_events_.clear();
    model_.step(frame_.intensity.data(), t, step_events_);
    const auto split = first_after(step_events_, t_end_ns);
    events.insert(events.end(), step_events_.begin(), split);
    pending_.insert(pending_.end(), split, step_events_.end());
    stats_.events_s += seconds_since(t0);
    // Ticks up to this sample (labels need no events and do not shape the sampling).
    label_ticks_up_to(std::min(t, t_end_ns), boxes);
    double next = static_cast<double>(max_dt_ns);
    if (config_.sampling.flow_px_per_sample > 0) {
      // Next interval from the optic-flow bound at the new sample (ESIM's bound).
      const double flow = flow_bound_pxps(t);
      stats_.max_flow_pxps = std::max(stats_.max_flow_pxps, flow);
      if (flow > 0) next = config_.sampling.flow_px_per_sample / flow * 1e9;
    } else {
      // Next interval from the observed rate of change of the log intensity.
      const double change = model_.last_max_log_change();
      if (change > 0) next = target_change / change * static_cast<double>(step_ns);
    }
    dt_ns_ = std::clamp(static_cast<int64_t>(std::min(next, 9e18)), min_dt_ns, max_dt_ns);
  }
  label_ticks_up_to(t_end_ns, boxes);
  delivered_ns_ = std::max(delivered_ns_, t_end_ns);
}

RecordingSummary write_recording(Simulator& sim, const std::filesystem::path& stem,
                                 double duration_s, double chunk_s) {
  return write_recording(sim, stem, duration_s, chunk_s, RecordingChunkFn{});
}

RecordingSummary write_recording(Simulator& sim, const std::filesystem::path& stem,
                                 double duration_s, double chunk_s, const RecordingChunkFn& on_chunk) {
  if (!(duration_s > 0 && chunk_s > 0)) {
    throw std::invalid_argument(fmt::format(
        "write_recording: duration_s {} and chunk_s {} must be positive", duration_s, chunk_s));
  }
  RecordingSummary summary;
  summary.events_path = stem.string() + "_td.dat";
  summary.boxes_path = stem.string() + "_bbox.npy";
  auto writer = events::open_writer(summary.events_path, sim.resolution());
  std::vector<events::Event> chunk;
  std::vector<events::Box> boxes;
  const auto end_ns = static_cast<int64_t>(std::llround(duration_s * 1e9));
  const auto chunk_ns = std::max<int64_t>(1, std::llround(chunk_s * 1e9));
  for (int64_t t = sim.time_ns(); t < end_ns;) {
    t = std::min(t + chunk_ns, end_ns);
    chunk.clear();
    const size_t first_box = boxes.size();
    sim.run_until(t, chunk, boxes);
    writer->write(chunk);
    summary.events += chunk.size();
    if (on_chunk) {
      on_chunk(chunk, std::span<const events::Box>(boxes).subspan(first_box), t);
    }
  }
  writer->close();
  events::write_boxes(summary.boxes_path, boxes);
  summary.boxes = boxes.size();
  return summary;
}

}  // namespace evrace::sim
