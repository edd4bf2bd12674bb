#include "evrace/core/px4_messages.hpp"

#include <limits>

namespace evrace::core::px4 {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::array<float, 3> kNaN3{kNaN, kNaN, kNaN};

}  // namespace

px4_msgs::msg::OffboardControlMode to_msg(const OffboardControlMode& in) {
  px4_msgs::msg::OffboardControlMode m;
  m.timestamp(in.timestamp_us);
  m.position(in.position);
  m.velocity(in.velocity);
  m.acceleration(in.acceleration);
  m.attitude(in.attitude);
  m.body_rate(in.body_rate);
  m.thrust_and_torque(false);
  m.direct_actuator(false);
  return m;
}

px4_msgs::msg::TrajectorySetpoint to_msg(const TrajectorySetpoint& in) {
  px4_msgs::msg::TrajectorySetpoint m;
  m.timestamp(in.timestamp_us);
  m.position(in.position);
  m.velocity(in.velocity);
  m.acceleration(kNaN3);
  m.jerk(kNaN3);
  m.yaw(in.yaw);
  m.yawspeed(in.yawspeed);
  return m;
}

px4_msgs::msg::VehicleCommand to_msg(const VehicleCommand& in) {
  px4_msgs::msg::VehicleCommand m;
  m.timestamp(in.timestamp_us);
  m.param1(in.param1);
  m.param2(in.param2);
  m.param3(in.param3);
  m.param4(kNaN);
  m.param5(std::numeric_limits<double>::quiet_NaN());
  m.param6(std::numeric_limits<double>::quiet_NaN());
  m.param7(kNaN);
  m.command(in.command);
  m.target_system(in.target_system);
  m.target_component(in.target_component);
  m.source_system(in.source_system);
  m.source_component(in.source_component);
  m.confirmation(0);
  m.from_external(in.from_external);
  return m;
}

px4_msgs::msg::VehicleCommandAck to_msg(const VehicleCommandAck& in) {
  px4_msgs::msg::VehicleCommandAck m;
  m.timestamp(in.timestamp_us);
  m.command(in.command);
  m.result(in.result);
  m.target_system(1);
  m.target_component(1);
  m.from_external(false);
  return m;
}

px4_msgs::msg::VehicleOdometry to_msg(const VehicleOdometry& in) {
  px4_msgs::msg::VehicleOdometry m;
  m.timestamp(in.timestamp_us);
  m.timestamp_sample(in.timestamp_us);
  m.pose_frame(px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_NED);
  m.position(in.position);
  m.q(in.q);
  m.velocity_frame(px4_msgs::msg::VehicleOdometry_Constants::VELOCITY_FRAME_NED);
  m.velocity(in.velocity);
  m.angular_velocity(in.angular_velocity);
  m.position_variance(kNaN3);
  m.orientation_variance(kNaN3);
  m.velocity_variance(kNaN3);
  m.reset_counter(0);
  m.quality(0);
  return m;
}

px4_msgs::msg::VehicleStatus to_msg(const VehicleStatus& in) {
  px4_msgs::msg::VehicleStatus m;
  m.timestamp(in.timestamp_us);
  m.arming_state(in.arming_state);
  m.nav_state(in.nav_state);
  m.nav_state_user_intention(in.nav_state);
  m.nav_state_timestamp(in.timestamp_us);
  m.vehicle_type(px4_msgs::msg::VehicleStatus_Constants::VEHICLE_TYPE_ROTARY_WING);
  m.system_type(2);  // MAV_TYPE_QUADROTOR
  m.system_id(1);
  m.component_id(1);
  m.pre_flight_checks_pass(true);
  return m;
}

OffboardControlMode from_msg(const px4_msgs::msg::OffboardControlMode& in) {
  OffboardControlMode out;
  out.timestamp_us = in.timestamp();
  out.position = in.position();
  out.velocity = in.velocity();
  out.acceleration = in.acceleration();
  out.attitude = in.attitude();
  out.body_rate = in.body_rate();
  return out;
}

TrajectorySetpoint from_msg(const px4_msgs::msg::TrajectorySetpoint& in) {
  TrajectorySetpoint out;
  out.timestamp_us = in.timestamp();
  out.position = in.position();
  out.velocity = in.velocity();
  out.yaw = in.yaw();
  out.yawspeed = in.yawspeed();
  return out;
}

VehicleCommand from_msg(const px4_msgs::msg::VehicleCommand& in) {
  VehicleCommand out;
  out.timestamp_us = in.timestamp();
  out.command = in.command();
  out.param1 = in.param1();
  out.param2 = in.param2();
  out.param3 = in.param3();
  out.target_system = in.target_system();
  out.target_component = in.target_component();
  out.source_system = in.source_system();
  out.source_component = in.source_component();
  out.from_external = in.from_external();
  return out;
}

VehicleCommandAck from_msg(const px4_msgs::msg::VehicleCommandAck& in) {
  VehicleCommandAck out;
  out.timestamp_us = in.timestamp();
  out.command = in.command();
  out.result = in.result();
  return out;
}

bool from_msg(const px4_msgs::msg::VehicleOdometry& in, VehicleOdometry& out) {
  using px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_NED;
  using px4_msgs::msg::VehicleOdometry_Constants::VELOCITY_FRAME_NED;
  if (in.pose_frame() != POSE_FRAME_NED || in.velocity_frame() != VELOCITY_FRAME_NED) return false;
  out.timestamp_us = in.timestamp();
  out.position = in.position();
  out.q = in.q();
  out.velocity = in.velocity();
  out.angular_velocity = in.angular_velocity();
  return true;
}

VehicleStatus from_msg(const px4_msgs::msg::VehicleStatus& in) {
  VehicleStatus out;
  out.timestamp_us = in.timestamp();
  out.nav_state = in.nav_state();
  out.arming_state = in.arming_state();
  // vehicle_status has no landed flag (PX4 has vehicle_land_detected): disarmed counts as on the
  // ground, since PX4 disarms by itself after a touchdown and refuses to disarm in the air.
  out.landed = in.arming_state() != kArmingStateArmed;
  return out;
}

}  // namespace evrace::core::px4
