#include "evrace/flightsim/px4_emulator.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace evrace::flightsim {

namespace px4 = core::px4;

namespace {

bool finite3(const std::array<float, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

uint64_t age_limit_us(double s) { return static_cast<uint64_t>(s * 1e6); }

}  // namespace

Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& ned) { return {ned.y(), ned.x(), -ned.z()}; }
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& enu) { return {enu.y(), enu.x(), -enu.z()}; }
double ned_yaw_to_enu(double yaw_ned) { return wrap_angle(std::numbers::pi / 2 - yaw_ned); }
double enu_yaw_to_ned(double yaw_enu) { return wrap_angle(std::numbers::pi / 2 - yaw_enu); }

Px4Emulator::Px4Emulator(const Px4EmulatorParams& params) : params_(params) {}

bool Px4Emulator::signal_present(uint64_t now_us, double timeout_s) const {
  return last_heartbeat_us_ && now_us >= *last_heartbeat_us_ &&
         now_us - *last_heartbeat_us_ <= age_limit_us(timeout_s);
}

void Px4Emulator::on_offboard_control_mode(const px4::OffboardControlMode& msg, uint64_t now_us) {
  ++counters_.heartbeats;
  last_heartbeat_us_ = now_us;
  heartbeat_velocity_ = msg.velocity;
}

void Px4Emulator::on_trajectory_setpoint(const px4::TrajectorySetpoint& msg, uint64_t now_us) {
  // Velocity control needs all three velocities; a yaw that is neither finite nor NaN-unset
  // cannot occur (NaN is "not controlled"), so only infinities are garbage there.
  if (!finite3(msg.velocity) || std::isinf(msg.yaw) || std::isinf(msg.yawspeed)) {
    ++counters_.rejected_setpoints;
    return;
  }
  ++counters_.setpoints;
  setpoint_ = msg;
  last_setpoint_us_ = now_us;
}

px4::VehicleCommandAck Px4Emulator::on_vehicle_command(const px4::VehicleCommand& msg,
                                                       uint64_t now_us, bool on_ground) {
  ++counters_.commands;
  px4::VehicleCommandAck ack{now_us, msg.command, px4::kResultAccepted};
  switch (msg.command) {
    case px4::kCmdComponentArmDisarm:
      if (msg.param1 == 1.0f) {
        armed_ = true;
      } else if (msg.param1 == 0.0f && on_ground) {
        armed_ = false;
      } else {
        ack.result = px4::kResultDenied;  // disarm in the air (no force flag) or a bad value
      }
      break;
    case px4::kCmdDoSetMode:
      if (msg.param2 == px4::kCustomMainModeOffboard) {
        if (signal_present(now_us, params_.signal_timeout_s) && heartbeat_velocity_) {
          nav_state_ = px4::kNavStateOffboard;
        } else {
          ack.result = px4::kResultDenied;  // PX4: "offboard signal not present"
        }
      } else if (msg.param2 == px4::kCustomMainModeAuto &&
                 msg.param3 == px4::kCustomSubModeAutoLoiter) {
        nav_state_ = px4::kNavStateAutoLoiter;
      } else if (msg.param2 == px4::kCustomMainModeAuto &&
                 msg.param3 == px4::kCustomSubModeAutoLand) {
        nav_state_ = px4::kNavStateAutoLand;
      } else {
        ack.result = px4::kResultUnsupported;
      }
      break;
    case px4::kCmdNavLand:
      nav_state_ = px4::kNavStateAutoLand;
      break;
    default:
      ack.result = px4::kResultUnsupported;
  }
  if (ack.result != px4::kResultAccepted) ++counters_.denied_commands;
  return ack;
}

VelocityCommand Px4Emulator::update(uint64_t now_us, const MulticopterState& state) {
  landed_ = state.on_ground;
  VelocityCommand cmd;
  cmd.thrust = armed_;
  cmd.yaw_rate = 0;
  if (!armed_) return cmd;
  if (nav_state_ == px4::kNavStateOffboard &&
      !signal_present(now_us, params_.offboard_loss_s)) {
    nav_state_ = px4::kNavStateAutoLoiter;
    ++counters_.offboard_losses;
  }
  switch (nav_state_) {
    case px4::kNavStateOffboard: {
      const bool fresh = last_setpoint_us_ && now_us >= *last_setpoint_us_ &&
                         now_us - *last_setpoint_us_ <= age_limit_us(params_.setpoint_timeout_s);
      if (fresh) {
        const auto& v = setpoint_.velocity;
        cmd.velocity = ned_to_enu(Eigen::Vector3d(v[0], v[1], v[2]));
        if (std::isfinite(setpoint_.yaw)) {
          cmd.yaw = ned_yaw_to_enu(setpoint_.yaw);
        } else if (std::isfinite(setpoint_.yawspeed)) {
          cmd.yaw_rate = -setpoint_.yawspeed;  // about down -> about up
        }
      }
      break;
    }
    case px4::kNavStateAutoLand:
      cmd.velocity = Eigen::Vector3d(0, 0, -params_.land_speed);
      if (state.on_ground) {  // touchdown: PX4's land detector, then auto-disarm
        armed_ = false;
        cmd.thrust = false;
        nav_state_ = px4::kNavStatePosctl;
      }
      break;
    default:  // Hold / position: stop where it is (a velocity loop holding zero)
      break;
  }
  return cmd;
}

px4::VehicleStatus Px4Emulator::status(uint64_t now_us) const {
  px4::VehicleStatus s;
  s.timestamp_us = now_us;
  s.nav_state = nav_state_;
  s.arming_state = armed_ ? px4::kArmingStateArmed : px4::kArmingStateDisarmed;
  s.landed = landed_;
  return s;
}

px4::VehicleOdometry odometry_message(const MulticopterState& state, const sim::Pose& pose,
                                      uint64_t now_us) {
  px4::VehicleOdometry o;
  o.timestamp_us = now_us;
  const Eigen::Vector3d p = enu_to_ned(state.position);
  const Eigen::Vector3d v = enu_to_ned(state.velocity);
  o.position = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  o.velocity = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
  // R_ned_frd = T * R_enu_flu * F with T = F = the axis swaps (ENU<->NED, FLU<->FRD).
  Eigen::Matrix3d T;
  T << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  Eigen::Matrix3d F = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Quaterniond q(Eigen::Matrix3d(T * pose.rotation * F));
  o.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  o.angular_velocity = {0, 0, static_cast<float>(-state.yaw_rate)};
  return o;
}

}  // namespace evrace::flightsim
