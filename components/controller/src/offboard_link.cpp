#include "evrace/controller/offboard_link.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>

namespace evrace::controller {

namespace px4 = core::px4;

std::string_view phase_name(FlightPhase phase) {
  switch (phase) {
    case FlightPhase::Idle: return "idle";
    case FlightPhase::Arming: return "arming";
    case FlightPhase::Takeoff: return "takeoff";
    case FlightPhase::Racing: return "racing";
    case FlightPhase::Landing: return "landing";
    case FlightPhase::Landed: return "landed";
  }
  return "?";
}

std::array<float, 3> flu_velocity_to_ned(double vx, double vy, double vz, double yaw_ned) {
  const double c = std::cos(yaw_ned), s = std::sin(yaw_ned);
  // forward = (c, s, 0), right = (-s, c, 0) in NED; left = -right; up = -down.
  return {static_cast<float>(vx * c + vy * s), static_cast<float>(vx * s - vy * c),
          static_cast<float>(-vz)};
}

double yaw_from_quaternion(const std::array<float, 4>& q) { return core::px4::yaw_of(q); }

OffboardLink::OffboardLink(const OffboardLinkParams& params) : params_(params) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(fmt::format("offboard link {} = {} must be positive", name, v));
    }
  };
  positive(params_.retry_s, "retry_s");
  positive(params_.takeoff_height_m, "takeoff_height_m");
  positive(params_.takeoff_speed, "takeoff_speed");
  positive(params_.odometry_timeout_s, "odometry_timeout_s");
  if (!(params_.preflight_s >= 0)) {
    throw std::invalid_argument(
        fmt::format("offboard link preflight_s = {} must be >= 0", params_.preflight_s));
  }
}

void OffboardLink::on_odometry(const px4::VehicleOdometry& msg, uint64_t now_us) {
  odometry_ = msg;
  odometry_at_us_ = now_us;
  if (!start_down_m_) start_down_m_ = msg.position[2];
}

void OffboardLink::on_status(const px4::VehicleStatus& msg) {
  status_ = msg;
  have_status_ = true;
}

std::optional<double> OffboardLink::height_m() const {
  if (!odometry_ || !start_down_m_) return std::nullopt;
  return static_cast<double>(*start_down_m_ - odometry_->position[2]);
}

void OffboardLink::start(uint64_t now_us) {
  if (phase_ != FlightPhase::Idle) return;
  phase_ = FlightPhase::Arming;
  phase_since_us_ = now_us;
}

void OffboardLink::land(uint64_t now_us) {
  if (phase_ == FlightPhase::Landing || phase_ == FlightPhase::Landed) return;
  phase_ = FlightPhase::Landing;
  phase_since_us_ = now_us;
  last_command_us_.reset();
}

px4::VehicleCommand OffboardLink::command(uint64_t now_us, uint32_t id, float p1, float p2,
                                          float p3) const {
  px4::VehicleCommand c;
  c.timestamp_us = now_us;
  c.command = id;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = p3;
  return c;
}

bool OffboardLink::due(uint64_t now_us) {
  if (last_command_us_ && now_us < *last_command_us_ + static_cast<uint64_t>(params_.retry_s * 1e6)) {
    return false;
  }
  last_command_us_ = now_us;
  return true;
}

bool OffboardLink::odometry_fresh(uint64_t now_us) const {
  return odometry_ && now_us >= odometry_at_us_ &&
         now_us - odometry_at_us_ <= static_cast<uint64_t>(params_.odometry_timeout_s * 1e6);
}

OffboardOutputs OffboardLink::tick(uint64_t now_us, const Setpoint& body) {
  OffboardOutputs out;
  out.heartbeat.timestamp_us = now_us;
  out.heartbeat.velocity = true;
  out.setpoint.timestamp_us = now_us;
  out.setpoint.velocity = {0, 0, 0};
  out.setpoint.yawspeed = 0;
  const bool offboard = have_status_ && status_.nav_state == px4::kNavStateOffboard;
  const bool armed = have_status_ && status_.arming_state == px4::kArmingStateArmed;

  switch (phase_) {
    case FlightPhase::Idle:
      break;
    case FlightPhase::Arming:
      if (offboard && armed) {
        phase_ = FlightPhase::Takeoff;
        phase_since_us_ = now_us;
      } else if (now_us >= phase_since_us_ + static_cast<uint64_t>(params_.preflight_s * 1e6) &&
                 due(now_us)) {
        if (!offboard) {
          out.commands.push_back(command(now_us, px4::kCmdDoSetMode, px4::kModeFlagCustom,
                                         px4::kCustomMainModeOffboard));
        }
        if (!armed) out.commands.push_back(command(now_us, px4::kCmdComponentArmDisarm, 1.0f));
      }
      break;
    case FlightPhase::Takeoff: {
      const auto h = height_m();
      if (h && *h >= params_.takeoff_height_m) {
        phase_ = FlightPhase::Racing;
        phase_since_us_ = now_us;
      } else if (odometry_fresh(now_us)) {
        out.setpoint.velocity = {0, 0, static_cast<float>(-params_.takeoff_speed)};
      }
      break;
    }
    case FlightPhase::Racing:
      if (odometry_fresh(now_us)) {
        out.setpoint.velocity =
            flu_velocity_to_ned(body.vx, body.vy, body.vz, yaw_from_quaternion(odometry_->q));
        out.setpoint.yawspeed = static_cast<float>(-body.yaw_rate);
      }
      break;
    case FlightPhase::Landing:
      if (have_status_ && !armed && status_.landed) {
        phase_ = FlightPhase::Landed;
      } else if ((!have_status_ || status_.nav_state != px4::kNavStateAutoLand) && due(now_us)) {
        out.commands.push_back(command(now_us, px4::kCmdNavLand));
      }
      break;
    case FlightPhase::Landed:
      break;
  }
  commands_sent_ += out.commands.size();
  return out;
}

}  // namespace evrace::controller
