#pragma once
// PX4's offboard interface (px4_msgs v1.15, uXRCE-DDS topics /fmu/in/* and /fmu/out/*), as plain
// structs for the DDS-free libraries: the controller's offboard link writes them, the flight
// simulator's PX4 emulator reads them; the nodes copy them to and from the px4_msgs types.
// Frames as PX4's: world NED (x north, y east, z down), body FRD; times in microseconds.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace evrace::core::px4 {

// vehicle_command.command (MAVLink MAV_CMD numbers) and the values evrace uses.
inline constexpr uint32_t kCmdNavLand = 21;              // VEHICLE_CMD_NAV_LAND
inline constexpr uint32_t kCmdDoSetMode = 176;           // VEHICLE_CMD_DO_SET_MODE
inline constexpr uint32_t kCmdComponentArmDisarm = 400;  // VEHICLE_CMD_COMPONENT_ARM_DISARM
inline constexpr float kModeFlagCustom = 1.0f;  // DO_SET_MODE param1: MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
inline constexpr float kCustomMainModeOffboard = 6.0f;  // DO_SET_MODE param2: PX4_CUSTOM_MAIN_MODE_OFFBOARD
inline constexpr float kCustomMainModeAuto = 4.0f;      // PX4_CUSTOM_MAIN_MODE_AUTO
inline constexpr float kCustomSubModeAutoLoiter = 3.0f; // param3 with AUTO
inline constexpr float kCustomSubModeAutoLand = 6.0f;

// vehicle_command_ack.result
inline constexpr uint8_t kResultAccepted = 0;
inline constexpr uint8_t kResultTemporarilyRejected = 1;
inline constexpr uint8_t kResultDenied = 2;
inline constexpr uint8_t kResultUnsupported = 3;

// vehicle_status.nav_state and arming_state (v1.15 numbering)
inline constexpr uint8_t kNavStatePosctl = 2;
inline constexpr uint8_t kNavStateAutoLoiter = 4;
inline constexpr uint8_t kNavStateOffboard = 14;
inline constexpr uint8_t kNavStateAutoLand = 18;
inline constexpr uint8_t kArmingStateDisarmed = 1;
inline constexpr uint8_t kArmingStateArmed = 2;

// /fmu/in/offboard_control_mode: the heartbeat PX4 needs at > 2 Hz to enter and stay in offboard.
struct OffboardControlMode {
  uint64_t timestamp_us = 0;
  bool position = false;
  bool velocity = false;
  bool acceleration = false;
  bool attitude = false;
  bool body_rate = false;
};

// /fmu/in/trajectory_setpoint: NaN = not controlled.
struct TrajectorySetpoint {
  static constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  uint64_t timestamp_us = 0;
  std::array<float, 3> position{kNaN, kNaN, kNaN};  // [m] NED
  std::array<float, 3> velocity{kNaN, kNaN, kNaN};  // [m/s] NED
  float yaw = kNaN;       // [rad] from north, clockwise (NED)
  float yawspeed = kNaN;  // [rad/s] about down
};

// /fmu/in/vehicle_command
struct VehicleCommand {
  uint64_t timestamp_us = 0;
  uint32_t command = 0;
  float param1 = 0, param2 = 0, param3 = 0;
  uint8_t target_system = 1, target_component = 1;
  uint8_t source_system = 1;
  uint16_t source_component = 1;
  bool from_external = true;
};

// /fmu/out/vehicle_command_ack (the fields evrace reads)
struct VehicleCommandAck {
  uint64_t timestamp_us = 0;
  uint32_t command = 0;
  uint8_t result = kResultAccepted;
};

// /fmu/out/vehicle_odometry: NED position, FRD->NED attitude (w, x, y, z), NED velocity.
struct VehicleOdometry {
  uint64_t timestamp_us = 0;
  std::array<float, 3> position{0, 0, 0};
  std::array<float, 4> q{1, 0, 0, 0};
  std::array<float, 3> velocity{0, 0, 0};
  std::array<float, 3> angular_velocity{0, 0, 0};  // [rad/s] body FRD
};

// /fmu/out/vehicle_status (the fields evrace reads)
struct VehicleStatus {
  uint64_t timestamp_us = 0;
  uint8_t nav_state = kNavStatePosctl;
  uint8_t arming_state = kArmingStateDisarmed;
  bool landed = true;  // from vehicle_land_detected in PX4; kept here for the emulator's users
};

// Heading of an FRD->NED attitude quaternion (w, x, y, z) [rad from north, clockwise].
inline double yaw_of(const std::array<float, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace evrace::core::px4
