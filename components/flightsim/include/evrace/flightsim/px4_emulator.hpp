#pragma once
// The part of PX4 a companion computer talks to in offboard mode, emulated for the flight
// simulator (the rules as PX4 v1.15 applies them; see README.md for what is left out):
//   - offboard mode needs the offboard_control_mode heartbeat first: DO_SET_MODE offboard is
//     denied unless one arrived within signal_timeout_s (PX4 wants > 2 Hz);
//   - arming by COMPONENT_ARM_DISARM (param1 1 = arm, 0 = disarm, disarm only on the ground);
//   - in offboard, the latest trajectory_setpoint is flown (velocity NED + yaw or yawspeed);
//     a setpoint older than setpoint_timeout_s is treated as zero velocity;
//   - heartbeat lost for offboard_loss_s (COM_OF_LOSS_T) -> Hold (AUTO_LOITER), as PX4's
//     failsafe without RC (COM_OBL_RC_ACT);
//   - NAV_LAND or DO_SET_MODE auto/land -> descend at land_speed, disarm on touchdown.
// Times are microseconds of the caller's clock (sim time or real time).

#include <cstdint>
#include <optional>

#include "evrace/core/px4_interface.hpp"
#include "evrace/flightsim/multicopter.hpp"

namespace evrace::flightsim {

struct Px4EmulatorParams {
  double signal_timeout_s = 0.5;    // [s] heartbeat age that still counts as an offboard signal
  double offboard_loss_s = 1.0;     // [s] COM_OF_LOSS_T
  double setpoint_timeout_s = 0.5;  // [s] trajectory_setpoint age before it is dropped
  double land_speed = 0.7;          // [m/s] MPC_LAND_SPEED
};

struct Px4Counters {
  uint64_t heartbeats = 0;
  uint64_t setpoints = 0;
  uint64_t rejected_setpoints = 0;  // NaN velocity in offboard velocity control, or non-finite
  uint64_t commands = 0;
  uint64_t denied_commands = 0;
  uint64_t offboard_losses = 0;
};

class Px4Emulator {
 public:
  explicit Px4Emulator(const Px4EmulatorParams& params = {});

  void on_offboard_control_mode(const core::px4::OffboardControlMode& msg, uint64_t now_us);
  void on_trajectory_setpoint(const core::px4::TrajectorySetpoint& msg, uint64_t now_us);
  // Applies the command and returns its acknowledgement.
  core::px4::VehicleCommandAck on_vehicle_command(const core::px4::VehicleCommand& msg,
                                                  uint64_t now_us, bool on_ground);

  // The command for the vehicle model at now_us (and the mode changes that time brings: offboard
  // loss, touchdown after landing). `state` is the vehicle's state now.
  VelocityCommand update(uint64_t now_us, const MulticopterState& state);

  core::px4::VehicleStatus status(uint64_t now_us) const;
  bool armed() const { return armed_; }
  uint8_t nav_state() const { return nav_state_; }
  const Px4Counters& counters() const { return counters_; }

 private:
  bool signal_present(uint64_t now_us, double timeout_s) const;

  Px4EmulatorParams params_;
  bool armed_ = false;
  bool landed_ = true;
  uint8_t nav_state_ = core::px4::kNavStatePosctl;
  std::optional<uint64_t> last_heartbeat_us_;
  bool heartbeat_velocity_ = false;  // the last heartbeat asked for velocity control
  std::optional<uint64_t> last_setpoint_us_;
  core::px4::TrajectorySetpoint setpoint_;
  Px4Counters counters_;
};

// Frames: the simulator's world is ENU (x east, y north, z up), PX4's NED (x north, y east, z down).
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& ned);
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& enu);
double ned_yaw_to_enu(double yaw_ned);  // NED yaw from north clockwise -> ENU yaw from east CCW
double enu_yaw_to_ned(double yaw_enu);

// The vehicle's odometry as PX4 publishes it (NED, attitude FRD -> NED).
core::px4::VehicleOdometry odometry_message(const MulticopterState& state, const sim::Pose& pose,
                                            uint64_t now_us);

}  // namespace evrace::flightsim
