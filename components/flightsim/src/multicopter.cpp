#include "evrace/flightsim/multicopter.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace evrace::flightsim {

namespace {

constexpr double kGravity = 9.81;  // [m/s^2]

void require_positive(double value, const char* name) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw std::invalid_argument(
        fmt::format("flight model {} = {} must be a positive number", name, value));
  }
}

Eigen::Vector2d clamp_norm(const Eigen::Vector2d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector2d(v * (max_norm / n)) : v;
}

}  // namespace

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

void validate(const VelocityLoopParams& p) {
  require_positive(p.k_xy, "k_xy");
  require_positive(p.k_z, "k_z");
  require_positive(p.acc_hor_max, "acc_hor_max");
  require_positive(p.acc_up_max, "acc_up_max");
  require_positive(p.acc_down_max, "acc_down_max");
  require_positive(p.vel_xy_max, "vel_xy_max");
  require_positive(p.vel_up_max, "vel_up_max");
  require_positive(p.vel_down_max, "vel_down_max");
  require_positive(p.yaw_rate_max, "yaw_rate_max");
  if (!(p.tilt_max_deg > 0 && p.tilt_max_deg < 90)) {
    throw std::invalid_argument(
        fmt::format("flight model tilt_max_deg = {} is not in (0, 90)", p.tilt_max_deg));
  }
}

Multicopter::Multicopter(const VelocityLoopParams& params, const MulticopterState& initial)
    : params_(params), state_(initial) {
  validate(params_);
  state_.yaw = wrap_angle(state_.yaw);
}

void Multicopter::step(double dt_s, const VelocityCommand& command) {
  if (!(dt_s > 0)) throw std::invalid_argument(fmt::format("flight model step dt {} s", dt_s));
  const VelocityLoopParams& p = params_;
  Eigen::Vector3d accel;
  if (command.thrust) {
    const Eigen::Vector2d v_xy_sp =
        clamp_norm(command.velocity.head<2>(), p.vel_xy_max);
    const double v_z_sp = std::clamp(command.velocity.z(), -p.vel_down_max, p.vel_up_max);
    const double tilt_acc = kGravity * std::tan(p.tilt_max_deg * std::numbers::pi / 180.0);
    const Eigen::Vector2d a_xy = clamp_norm(p.k_xy * (v_xy_sp - state_.velocity.head<2>()),
                                            std::min(p.acc_hor_max, tilt_acc));
    const double a_z =
        std::clamp(p.k_z * (v_z_sp - state_.velocity.z()), -p.acc_down_max, p.acc_up_max);
    accel = Eigen::Vector3d(a_xy.x(), a_xy.y(), a_z);
  } else {
    accel = Eigen::Vector3d(0, 0, -kGravity);
  }
  // The floor holds the drone: no acceleration into it, no sliding along it.
  if (state_.on_ground && accel.z() <= 0) {
    accel.setZero();
    state_.velocity.setZero();
  }
  state_.velocity += accel * dt_s;
  state_.position += state_.velocity * dt_s;
  state_.on_ground = false;
  if (state_.position.z() <= 0) {
    state_.position.z() = 0;
    state_.velocity.setZero();
    state_.on_ground = true;
  }
  state_.acceleration = accel;

  double rate = command.yaw ? wrap_angle(*command.yaw - state_.yaw) / dt_s : command.yaw_rate;
  if (!command.thrust || state_.on_ground) rate = 0;
  rate = std::clamp(rate, -p.yaw_rate_max, p.yaw_rate_max);
  state_.yaw = wrap_angle(state_.yaw + rate * dt_s);
  state_.yaw_rate = rate;
}

sim::Pose Multicopter::pose() const {
  // Thrust along a + g: pitch (nose down positive) from the forward part, roll from the left part.
  const double c = std::cos(state_.yaw), s = std::sin(state_.yaw);
  const Eigen::Vector3d& a = state_.acceleration;
  const double a_forward = c * a.x() + s * a.y();
  const double a_left = -s * a.x() + c * a.y();
  const double up = std::max(kGravity + a.z(), 0.1);
  const double pitch = state_.on_ground ? 0.0 : std::atan2(a_forward, up);
  const double roll = state_.on_ground ? 0.0 : -std::atan2(a_left, std::hypot(a_forward, up));
  return sim::pose_from_ypr(state_.position, state_.yaw, pitch, roll);
}

}  // namespace evrace::flightsim
