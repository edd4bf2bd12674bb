#pragma once
// core::px4's plain structs (px4_interface.hpp) to and from the px4_msgs v1.15 wire types: the
// controller node and the flight simulator node copy with these, the libraries never see DDS.
// Fields the plain structs do not carry are written as PX4 writes them when unused (NaN for
// uncontrolled setpoint axes, frames NED, variances NaN).

#include "evrace/core/px4_interface.hpp"
#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleCommandAck.h"
#include "px4_msgs/msg/VehicleOdometry.h"
#include "px4_msgs/msg/VehicleStatus.h"

namespace evrace::core::px4 {

px4_msgs::msg::OffboardControlMode to_msg(const OffboardControlMode& in);
px4_msgs::msg::TrajectorySetpoint to_msg(const TrajectorySetpoint& in);
px4_msgs::msg::VehicleCommand to_msg(const VehicleCommand& in);
px4_msgs::msg::VehicleCommandAck to_msg(const VehicleCommandAck& in);
px4_msgs::msg::VehicleOdometry to_msg(const VehicleOdometry& in);
px4_msgs::msg::VehicleStatus to_msg(const VehicleStatus& in);

OffboardControlMode from_msg(const px4_msgs::msg::OffboardControlMode& in);
TrajectorySetpoint from_msg(const px4_msgs::msg::TrajectorySetpoint& in);
VehicleCommand from_msg(const px4_msgs::msg::VehicleCommand& in);
VehicleCommandAck from_msg(const px4_msgs::msg::VehicleCommandAck& in);
// Odometry in another pose or velocity frame than NED is not converted: returns false.
bool from_msg(const px4_msgs::msg::VehicleOdometry& in, VehicleOdometry& out);
VehicleStatus from_msg(const px4_msgs::msg::VehicleStatus& in);

}  // namespace evrace::core::px4
