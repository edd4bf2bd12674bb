#include "evrace/controller/control_law.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace evrace::controller {

namespace {

constexpr double kNsPerS = 1e9;

double seconds(int64_t ns) { return static_cast<double>(ns) / kNsPerS; }

double saturate(double v, double limit) { return std::clamp(v, -limit, limit); }

// Moves `from` toward `to` by at most `step`.
double rate_limit(double from, double to, double step) { return from + std::clamp(to - from, -step, step); }

void require_non_negative(const char* name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(fmt::format("controller: {} = {} must be a finite number >= 0", name, v));
  }
}

}  // namespace

void validate(const ControlParams& p) {
  require_non_negative("v_long", p.v_long);
  require_non_negative("k_lat", p.k_lat);
  require_non_negative("k_ver", p.k_ver);
  require_non_negative("max_lateral", p.max_lateral);
  require_non_negative("max_vertical", p.max_vertical);
  require_non_negative("k_yaw", p.k_yaw);
  require_non_negative("max_yaw_rate", p.max_yaw_rate);
  require_non_negative("search_speed", p.search_speed);
  require_non_negative("k_search_yaw", p.k_search_yaw);
  require_non_negative("approach_speed", p.approach_speed);
  require_non_negative("approach_distance_m", p.approach_distance_m);
  if (!(p.approach_fraction > 0 && p.approach_fraction <= 1)) {
    throw std::invalid_argument(fmt::format("controller: approach_fraction = {} must be in (0, 1]", p.approach_fraction));
  }
  if (!(p.max_accel > 0.0) || !std::isfinite(p.max_accel)) {
    throw std::invalid_argument(fmt::format("controller: max_accel = {} must be > 0", p.max_accel));
  }
  if (!std::isfinite(p.search_yaw_rate) || std::abs(p.search_yaw_rate) > p.max_yaw_rate) {
    throw std::invalid_argument(fmt::format("controller: search_yaw_rate = {} must be within max_yaw_rate = {}",
                                            p.search_yaw_rate, p.max_yaw_rate));
  }
  if (!(p.stale_after_s > 0.0) || !(p.search_after_s > 0.0)) {
    throw std::invalid_argument(fmt::format("controller: stale_after_s = {} and search_after_s = {} must be > 0",
                                            p.stale_after_s, p.search_after_s));
  }
  if (!(p.land_after_s >= p.search_after_s)) {
    throw std::invalid_argument(fmt::format("controller: land_after_s = {} must not be before search_after_s = {}",
                                            p.land_after_s, p.search_after_s));
  }
  if (p.image_width == 0 || p.image_height == 0) {
    throw std::invalid_argument(
        fmt::format("controller: image {}x{} (width x height) must not be empty", p.image_width, p.image_height));
  }
}

std::string_view mode_name(Mode mode) {
  switch (mode) {
    case Mode::Hover: return "hover";
    case Mode::Track: return "track";
    case Mode::Search: return "search";
    case Mode::Land: return "land";
  }
  return "?";
}

ImageBasedController::ImageBasedController(const ControlParams& params) : params_(params) { validate(params_); }

void ImageBasedController::on_detections(int64_t t_ns) {
  if (t_ns < last_input_ns_) return;  // an older message: it says nothing new about liveness
  last_input_ns_ = t_ns;
  last_message_ns_ = t_ns;
  lost_ = false;
}

bool ImageBasedController::on_target(int64_t t_ns, double centre_x, double centre_y) {
  const bool in_image = std::isfinite(centre_x) && std::isfinite(centre_y) && centre_x >= 0.0 &&
                        centre_y >= 0.0 && centre_x <= params_.image_width && centre_y <= params_.image_height;
  if (!in_image || t_ns < last_input_ns_) {
    ++counters_.rejected_targets;
    return false;
  }
  on_detections(t_ns);
  last_target_ns_ = t_ns;
  passed_ = false;
  target_x_ = centre_x;
  target_y_ = centre_y;
  ++counters_.targets;
  return true;
}

bool ImageBasedController::on_search_bearing(int64_t t_ns, double bearing_rad) {
  if (!std::isfinite(bearing_rad) || std::abs(bearing_rad) > 4.0 || t_ns < last_input_ns_) {
    ++counters_.rejected_targets;
    return false;
  }
  search_bearing_ = bearing_rad;
  return true;
}

bool ImageBasedController::on_gate_distance(int64_t t_ns, double distance_m) {
  if (!std::isfinite(distance_m) || distance_m < 0 || t_ns < last_input_ns_) {
    ++counters_.rejected_targets;
    return false;
  }
  gate_distance_ = distance_m;
  return true;
}

void ImageBasedController::on_gate_passed(int64_t t_ns) {
  if (t_ns < last_input_ns_) {
    ++counters_.rejected_targets;
    return;
  }
  on_detections(t_ns);
  passed_ = true;
}

void ImageBasedController::on_detections_lost(int64_t t_ns) {
  last_input_ns_ = std::max(last_input_ns_, t_ns);
  lost_ = true;
}

Setpoint ImageBasedController::command(int64_t now_ns) const {
  Setpoint s;
  s.t_ns = now_ns;
  const double since_message =
      last_message_ns_ ? seconds(now_ns - *last_message_ns_) : seconds(now_ns - *start_ns_);
  const double since_target = last_target_ns_ ? seconds(now_ns - *last_target_ns_) : seconds(now_ns - *start_ns_);
  if (landing_ || since_target >= params_.land_after_s) {
    s.mode = Mode::Land;  // zero velocity: the PX4 side commands the landing
    return s;
  }
  if (lost_ || !last_message_ns_ || since_message >= params_.stale_after_s) {
    s.mode = Mode::Hover;
    return s;
  }
  if (!last_target_ns_ || passed_ || since_target >= params_.search_after_s) {
    s.mode = Mode::Search;
    s.vx = params_.search_speed;
    s.yaw_rate = params_.search_yaw_rate;
    if (search_bearing_ && params_.k_search_yaw > 0) {
      // Toward the map's next gate (bearing right positive, yaw rate FLU left positive), still
      // at search_speed: turning on the spot behind a gate (forward scaled by cos(bearing))
      // measured worse at 1 m/s (bench race oracle + map 95 % instead of 100 %: frames).
      s.yaw_rate = -saturate(params_.k_search_yaw * *search_bearing_, std::abs(params_.search_yaw_rate));
    }
    return s;
  }
  const double ex = 0.5 * params_.image_width - target_x_;   // I_cx - c_x
  const double ey = 0.5 * params_.image_height - target_y_;  // I_cy - c_y
  s.mode = Mode::Track;
  s.vx = params_.v_long;
  if (params_.approach_speed > 0 && gate_distance_ && *gate_distance_ < params_.approach_distance_m) {
    s.vx = std::min({s.vx, params_.approach_speed, params_.approach_fraction * params_.v_long});
  }
  s.vy = saturate(params_.k_lat * ex, params_.max_lateral);
  s.vz = saturate(params_.k_ver * ey, params_.max_vertical);
  s.yaw_rate = saturate(params_.k_yaw * ex, params_.max_yaw_rate);
  return s;
}

Setpoint ImageBasedController::limited(const Setpoint& wanted, int64_t now_ns) const {
  // Every mode ramps, hover and land included: the setpoint never jumps by more than
  // max_accel * dt on an axis. Before the first update the vehicle is at rest.
  const Setpoint previous = last_ ? *last_ : Setpoint{now_ns, Mode::Hover, 0, 0, 0, 0};
  Setpoint s = wanted;
  const double step = params_.max_accel * seconds(now_ns - previous.t_ns);
  s.vx = rate_limit(previous.vx, wanted.vx, step);
  s.vy = rate_limit(previous.vy, wanted.vy, step);
  s.vz = rate_limit(previous.vz, wanted.vz, step);
  return s;
}

Setpoint ImageBasedController::update(int64_t now_ns) {
  if (last_ && now_ns < last_->t_ns) {
    ++counters_.rejected_updates;
    return *last_;
  }
  if (!start_ns_) start_ns_ = now_ns;
  const Setpoint wanted = command(now_ns);
  if (wanted.mode == Mode::Land) landing_ = true;
  last_ = limited(wanted, now_ns);
  return *last_;
}

}  // namespace evrace::controller
