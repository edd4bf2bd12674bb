#include "evrace/sim/sim_params.hpp"

#include <fmt/core.h>

#include <stdexcept>

namespace evrace::sim {

using core::ParamError;
using core::Range;

void read_sim_params(core::ParamFile& f, SimConfig& c) {
  unsigned long seed = c.seed;
  f.get("seed", seed, Range{0, 1.8e19});
  c.seed = seed;

  unsigned w = c.camera.width, h = c.camera.height;
  f.get("camera.width", w, Range{16, 4096});
  f.get("camera.height", h, Range{16, 4096});
  c.camera.width = w;
  c.camera.height = h;
  f.get("camera.hfov_deg", c.camera.hfov_deg, Range{1, 179});
  f.get("camera.vfov_deg", c.camera.vfov_deg, Range{1, 179});
  f.get("camera.uptilt_deg", c.camera.uptilt_deg, Range{-60, 60});
  f.get("camera.near_m", c.camera.near_m, Range{0.001, 1});
  f.get("render.aa_grid", c.render.aa_grid, Range{1, 8});

  EventModelConfig& e = c.events;
  f.get("events.threshold_on", e.threshold_on, Range{0.01, 2});
  f.get("events.threshold_off", e.threshold_off, Range{0.01, 2});
  f.get("events.threshold_sigma", e.threshold_sigma, Range{0, 0.5});
  f.get("events.threshold_min", e.threshold_min, Range{0.001, 2});
  f.get("events.refractory_s", e.refractory_s, Range{0, 0.1});
  f.get("events.lin_log_dn", e.lin_log_dn, Range{0.01, 255});
  f.get("events.cutoff_hz", e.cutoff_hz, Range{0, 1e5});
  f.get("events.cutoff_bright_dn", e.cutoff_bright_dn, Range{0.01, 1e5});
  f.get("events.cutoff_min_ratio", e.cutoff_min_ratio, Range{0.001, 1});
  f.get("events.leak_rate_hz", e.leak_rate_hz, Range{0, 10});
  f.get("events.leak_rate_sigma", e.leak_rate_sigma, Range{0, 1});
  f.get("events.shot_noise_rate_hz", e.shot_noise_rate_hz, Range{0, 100});
  f.get("events.shot_bright_dn", e.shot_bright_dn, Range{0.01, 1e5});
  f.get("events.shot_dim_gain_max", e.shot_dim_gain_max, Range{1, 1000});
  f.get("events.hot_pixel_fraction", e.hot_pixel_fraction, Range{0, 0.1});
  f.get("events.hot_pixel_rate_hz", e.hot_pixel_rate_hz, Range{0, 1e5});
  f.get("events.max_event_rate_eps", e.max_event_rate_eps, Range{0, 1e10});
  f.get("events.rate_bucket_s", e.rate_bucket_s, Range{1e-6, 1});

  f.get("labels.min_box_px", c.labels.min_box_px, Range{0, 4096});
  f.get("labels.min_visible_fraction", c.labels.min_visible_fraction, Range{0, 1});

  f.get("sampling.flow_px_per_sample", c.sampling.flow_px_per_sample, Range{0, 16});
  f.get("sampling.change_fraction", c.sampling.change_fraction, Range{0.01, 4});
  f.get("sampling.min_rate_hz", c.sampling.min_rate_hz, Range{1, 1e6});
  f.get("sampling.max_rate_hz", c.sampling.max_rate_hz, Range{1, 1e6});
  f.get("sampling.label_rate_hz", c.sampling.label_rate_hz, Range{1, 1e4});

  SceneConfig& s = c.scene;
  f.get("scene.room.length_m", s.room.length_m, Range{2, 1000});
  f.get("scene.room.width_m", s.room.width_m, Range{2, 1000});
  f.get("scene.room.height_m", s.room.height_m, Range{2, 100});
  f.get("scene.lights.level", s.lights.level, Range{0, 100});
  f.get("scene.lights.flicker_hz", s.lights.flicker_hz, Range{0, 1e4});
  f.get("scene.lights.flicker_depth", s.lights.flicker_depth, Range{0, 1});
  f.get("scene.white_dn", s.white_dn, Range{0.01, 1e5});
  f.get("scene.gates.count", s.layout.count, Range{0, 32});
  f.get("scene.gates.centre_height_min_m", s.layout.centre_height_min_m, Range{0.95, 100});
  f.get("scene.gates.centre_height_max_m", s.layout.centre_height_max_m, Range{0.95, 100});
  f.get("scene.gates.wall_margin_m", s.layout.wall_margin_m, Range{0.95, 100});
  f.get("scene.gates.min_spacing_m", s.layout.min_spacing_m, Range{0, 100});
  f.get("scene.gates.yaw_jitter_rad", s.layout.yaw_jitter_rad, Range{0, 3.2});
  f.get("scene.gates_moved", s.gates_moved);
  f.get("scene.move_shift_m", s.move_shift_m, Range{0, 100});
  f.get("scene.move_yaw_rad", s.move_yaw_rad, Range{0, 3.2});

  TrajectoryConfig& t = c.trajectory;
  std::string kind = t.kind == TrajectoryKind::Spin       ? "spin"
                     : t.kind == TrajectoryKind::RaceLine ? "race_line"
                                                          : "random";
  f.get("trajectory.kind", kind, {"random", "spin", "race_line"});
  t.kind = kind == "spin"        ? TrajectoryKind::Spin
           : kind == "race_line" ? TrajectoryKind::RaceLine
                                 : TrajectoryKind::Random;
  RandomPathConfig& r = t.random;
  f.get("trajectory.random.duration_s", r.duration_s, Range{0.1, 1e5});
  f.get("trajectory.random.speed_min_mps", r.speed_min_mps, Range{0.01, 50});
  f.get("trajectory.random.speed_max_mps", r.speed_max_mps, Range{0.01, 50});
  f.get("trajectory.random.yaw_rate_max_radps", r.yaw_rate_max_radps, Range{0, 20});
  f.get("trajectory.random.tilt_max_rad", r.tilt_max_rad, Range{0, 1.5});
  f.get("trajectory.random.height_min_m", r.height_min_m, Range{0.1, 100});
  f.get("trajectory.random.height_max_m", r.height_max_m, Range{0.1, 100});
  f.get("trajectory.random.wall_margin_m", r.wall_margin_m, Range{0.1, 100});
  f.get("trajectory.spin_rate_radps", t.spin_rate_radps, Range{-20, 20});
  f.get("trajectory.spin_height_m", t.spin_height_m, Range{0.1, 100});
  f.get("trajectory.race_speed_mps", t.race_speed_mps, Range{0.1, 50});
}

SimConfig load_sim_config(const std::string& path, const std::vector<std::string>& overrides) {
  core::ParamFile f = core::ParamFile::load(path, "sim");
  f.apply_overrides(overrides);
  SimConfig c;
  read_sim_params(f, c);
  f.finish();
  try {
    validate(c);  // cross-checks (max_rate_hz >= min_rate_hz, ...)
  } catch (const std::invalid_argument& e) {
    throw ParamError(fmt::format("{}: {}", f.source(), e.what()));
  }
  if (c.scene.layout.centre_height_min_m > c.scene.layout.centre_height_max_m) {
    throw ParamError(fmt::format("{}: sim.scene.gates.centre_height_min_m {} exceeds "
                                 "centre_height_max_m {}",
                                 f.source(), c.scene.layout.centre_height_min_m,
                                 c.scene.layout.centre_height_max_m));
  }
  return c;
}

}  // namespace evrace::sim
