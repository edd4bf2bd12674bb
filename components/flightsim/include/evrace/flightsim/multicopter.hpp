#pragma once
// A multicopter as PX4's velocity loop flies it, for closed-loop racing without a physics
// engine. The model (written down in components/flightsim/README.md):
//   a_wanted = k_v * (v_setpoint - v)            per axis group (horizontal, vertical): PX4's
//                                                MPC_XY_VEL_P_ACC / MPC_Z_VEL_P_ACC, no I or D
//   |a_xy| <= min(acc_hor_max, g tan(tilt_max))  MPC_ACC_HOR_MAX, MPC_TILTMAX_AIR
//   -acc_down_max <= a_z <= acc_up_max           MPC_ACC_DOWN_MAX, MPC_ACC_UP_MAX
//   v += a dt, p += v dt                          (semi-implicit Euler)
//   yaw follows the yaw setpoint or yaw rate, |yaw rate| <= yaw_rate_max (MPC_YAWRAUTO_MAX)
//   roll and pitch are those that tilt the thrust along a + g (what the attitude loop does)
// The setpoint's velocities are clamped to MPC_XY_VEL_MAX / MPC_Z_VEL_MAX_UP / _DN first. On the
// floor (z = 0) the drone cannot go lower; disarmed, it has no thrust (it falls).
// World frame: the simulator's (metres, z up; ENU with x = east, y = north).

#include <Eigen/Core>
#include <optional>

#include "evrace/sim/pose.hpp"

namespace evrace::flightsim {

struct VelocityLoopParams {
  double k_xy = 1.8;             // [1/s] MPC_XY_VEL_P_ACC (PX4 v1.15 default)
  double k_z = 4.0;              // [1/s] MPC_Z_VEL_P_ACC
  double acc_hor_max = 3.0;      // [m/s^2] MPC_ACC_HOR_MAX
  double acc_up_max = 4.0;       // [m/s^2] MPC_ACC_UP_MAX
  double acc_down_max = 3.0;     // [m/s^2] MPC_ACC_DOWN_MAX
  double tilt_max_deg = 45.0;    // [deg] MPC_TILTMAX_AIR
  double vel_xy_max = 12.0;      // [m/s] MPC_XY_VEL_MAX
  double vel_up_max = 3.0;       // [m/s] MPC_Z_VEL_MAX_UP
  double vel_down_max = 1.5;     // [m/s] MPC_Z_VEL_MAX_DN
  double yaw_rate_max = 0.785;   // [rad/s] MPC_YAWRAUTO_MAX (45 deg/s)
};

// Throws std::invalid_argument naming the field and value (non-positive gains or limits).
void validate(const VelocityLoopParams& params);

// What the vehicle is asked to do, in the world frame (ENU). yaw: absolute heading (0 = +x,
// counter-clockwise), or yaw_rate when yaw is not set.
struct VelocityCommand {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // [m/s]
  std::optional<double> yaw;                           // [rad]
  double yaw_rate = 0;                                 // [rad/s] when yaw is not set
  bool thrust = true;  // false: motors off (disarmed)
};

struct MulticopterState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // [m] world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // [m/s] world
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // [m/s^2] world, last step
  double yaw = 0;        // [rad] heading, wrapped to (-pi, pi]
  double yaw_rate = 0;   // [rad/s] last step
  bool on_ground = true;
};

class Multicopter {
 public:
  Multicopter(const VelocityLoopParams& params, const MulticopterState& initial);  // validate()s

  // Advances by dt_s (> 0) following `command`.
  void step(double dt_s, const VelocityCommand& command);

  const MulticopterState& state() const { return state_; }
  // Body pose for the camera: position, yaw, and the tilt that makes the last acceleration.
  sim::Pose pose() const;
  const VelocityLoopParams& params() const { return params_; }

 private:
  VelocityLoopParams params_;
  MulticopterState state_;
};

// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

}  // namespace evrace::flightsim
