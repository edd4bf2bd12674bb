#pragma once
// The stack's topics, each named once (like PX4's message list): every node, tool and test takes
// its default topic from here; params and remaps may still move a topic elsewhere. QoS: each
// topic's profile in params/qos/evrace_qos.xml is named after it; without one, the fallback
// noted here applies (core::profiles).

#include <string_view>

namespace evrace::core::topics {

// event_camera_msgs/msg/EventPacket (evt3, mono, libcaer): driver, player, flightsim -> detector,
// recorder. Sensor QoS (best effort, keep last 5).
inline constexpr std::string_view kEvents = "/event_camera/events";
// vision_msgs/msg/Detection2DArray, boxes in sensor pixels: detector -> planner, viewer, recorder.
// ROS default QoS (reliable, keep last 10).
inline constexpr std::string_view kDetections = "/detector/detections";

// evrace_msgs/msg/TargetGate, one per detection window: planner -> controller. ROS default QoS.
inline constexpr std::string_view kTarget = "/planner/target";
// evrace_msgs/msg/RaceStatus, the stack's belief (gates it thinks it passed): planner. Default QoS.
inline constexpr std::string_view kPlannerStatus = "/planner/race_status";
// geometry_msgs/msg/TwistStamped, body FLU velocity (ROS convention): controller. Default QoS.
inline constexpr std::string_view kCmdVel = "/controller/cmd_vel";

// PX4 v1.15 uXRCE-DDS topics (px4_msgs). /fmu/in/*: controller -> PX4 (writers reliable,
// PX4-side readers best effort, which matches any writer); /fmu/out/*: PX4 -> controller (PX4's
// writers are best effort, so readers must be too: sensor QoS).
inline constexpr std::string_view kFmuOffboardControlMode = "/fmu/in/offboard_control_mode";
inline constexpr std::string_view kFmuTrajectorySetpoint = "/fmu/in/trajectory_setpoint";
inline constexpr std::string_view kFmuVehicleCommand = "/fmu/in/vehicle_command";
inline constexpr std::string_view kFmuVehicleOdometry = "/fmu/out/vehicle_odometry";
inline constexpr std::string_view kFmuVehicleStatus = "/fmu/out/vehicle_status";
inline constexpr std::string_view kFmuVehicleCommandAck = "/fmu/out/vehicle_command_ack";

// The flight simulator's ground truth. nav_msgs/msg/Odometry in the world frame "map" (ENU),
// child "base_link" (FLU): for ROS tools (Foxglove, RViz). Sensor QoS.
inline constexpr std::string_view kSimOdometry = "/flightsim/odometry";
// evrace_msgs/msg/RaceStatus, the referee's truth (gates passed in order, crash). Default QoS.
inline constexpr std::string_view kSimRaceStatus = "/flightsim/race_status";
// vision_msgs/msg/Detection2DArray, the camera's truth boxes (the oracle detector over DDS: remap
// the planner's /detector/detections to it to tell perception from control). Default QoS.
inline constexpr std::string_view kSimGateTruth = "/flightsim/gate_truth";

}  // namespace evrace::core::topics
