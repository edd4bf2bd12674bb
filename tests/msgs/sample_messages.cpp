#include "sample_messages.hpp"

#include <cmath>
#include <limits>

#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h"
#include "diagnostic_msgs/msg/DiagnosticStatusPubSubTypes.h"
#include "diagnostic_msgs/msg/KeyValuePubSubTypes.h"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace_msgs/msg/RaceStatusPubSubTypes.h"
#include "evrace_msgs/msg/TargetGatePubSubTypes.h"
#include "geometry_msgs/msg/PointPubSubTypes.h"
#include "geometry_msgs/msg/PosePubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovariancePubSubTypes.h"
#include "geometry_msgs/msg/QuaternionPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistWithCovariancePubSubTypes.h"
#include "geometry_msgs/msg/Vector3PubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandAckPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandPubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "px4_msgs/msg/VehicleStatusPubSubTypes.h"
#include "std_msgs/msg/HeaderPubSubTypes.h"
#include "vision_msgs/msg/BoundingBox2DPubSubTypes.h"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"
#include "vision_msgs/msg/Detection2DPubSubTypes.h"
#include "vision_msgs/msg/ObjectHypothesisPubSubTypes.h"
#include "vision_msgs/msg/ObjectHypothesisWithPosePubSubTypes.h"
#include "vision_msgs/msg/Point2DPubSubTypes.h"
#include "vision_msgs/msg/Pose2DPubSubTypes.h"

#include "cdr_helpers.hpp"

namespace evrace::msgs::test {
namespace {

using nlohmann::json;

// ---- JSON of field values (names as in the .msg files) ----

json j_u64(std::uint64_t v) { return std::to_string(v); }

json j_float(double v)
{
  if (std::isnan(v)) {
    return "NaN";
  }
  if (std::isinf(v)) {
    return v > 0 ? "Infinity" : "-Infinity";
  }
  return v;
}

template <class Array>
json j_floats(const Array& values)
{
  json out = json::array();
  for (auto v : values) {
    out.push_back(j_float(static_cast<double>(v)));
  }
  return out;
}

json to_json(const builtin_interfaces::msg::Time& m)
{
  return {{"sec", m.sec()}, {"nanosec", m.nanosec()}};
}
json to_json(const std_msgs::msg::Header& m)
{
  return {{"stamp", to_json(m.stamp())}, {"frame_id", m.frame_id()}};
}
json to_json(const event_camera_msgs::msg::EventPacket& m)
{
  return {{"header", to_json(m.header())}, {"height", m.height()}, {"width", m.width()},
          {"seq", j_u64(m.seq())}, {"time_base", j_u64(m.time_base())}, {"encoding", m.encoding()},
          {"is_bigendian", m.is_bigendian()}, {"events", m.events()}};
}
json to_json(const geometry_msgs::msg::Point& m)
{
  return {{"x", j_float(m.x())}, {"y", j_float(m.y())}, {"z", j_float(m.z())}};
}
json to_json(const geometry_msgs::msg::Vector3& m)
{
  return {{"x", j_float(m.x())}, {"y", j_float(m.y())}, {"z", j_float(m.z())}};
}
json to_json(const geometry_msgs::msg::Quaternion& m)
{
  return {{"x", j_float(m.x())}, {"y", j_float(m.y())}, {"z", j_float(m.z())}, {"w", j_float(m.w())}};
}
json to_json(const geometry_msgs::msg::Pose& m)
{
  return {{"position", to_json(m.position())}, {"orientation", to_json(m.orientation())}};
}
json to_json(const geometry_msgs::msg::PoseWithCovariance& m)
{
  return {{"pose", to_json(m.pose())}, {"covariance", j_floats(m.covariance())}};
}
json to_json(const geometry_msgs::msg::Twist& m)
{
  return {{"linear", to_json(m.linear())}, {"angular", to_json(m.angular())}};
}
json to_json(const geometry_msgs::msg::TwistStamped& m)
{
  return {{"header", to_json(m.header())}, {"twist", to_json(m.twist())}};
}
json to_json(const geometry_msgs::msg::TwistWithCovariance& m)
{
  return {{"twist", to_json(m.twist())}, {"covariance", j_floats(m.covariance())}};
}
json to_json(const nav_msgs::msg::Odometry& m)
{
  return {{"header", to_json(m.header())}, {"child_frame_id", m.child_frame_id()},
          {"pose", to_json(m.pose())}, {"twist", to_json(m.twist())}};
}
json to_json(const vision_msgs::msg::Point2D& m)
{
  return {{"x", j_float(m.x())}, {"y", j_float(m.y())}};
}
json to_json(const vision_msgs::msg::Pose2D& m)
{
  return {{"position", to_json(m.position())}, {"theta", j_float(m.theta())}};
}
json to_json(const vision_msgs::msg::BoundingBox2D& m)
{
  return {{"center", to_json(m.center())}, {"size_x", j_float(m.size_x())}, {"size_y", j_float(m.size_y())}};
}
json to_json(const vision_msgs::msg::ObjectHypothesis& m)
{
  return {{"class_id", m.class_id()}, {"score", j_float(m.score())}};
}
json to_json(const vision_msgs::msg::ObjectHypothesisWithPose& m)
{
  return {{"hypothesis", to_json(m.hypothesis())}, {"pose", to_json(m.pose())}};
}
json to_json(const vision_msgs::msg::Detection2D& m)
{
  json results = json::array();
  for (const auto& r : m.results()) {
    results.push_back(to_json(r));
  }
  return {{"header", to_json(m.header())}, {"results", results}, {"bbox", to_json(m.bbox())}, {"id", m.id()}};
}
json to_json(const vision_msgs::msg::Detection2DArray& m)
{
  json detections = json::array();
  for (const auto& d : m.detections()) {
    detections.push_back(to_json(d));
  }
  return {{"header", to_json(m.header())}, {"detections", detections}};
}
json to_json(const diagnostic_msgs::msg::KeyValue& m)
{
  return {{"key", m.key()}, {"value", m.value()}};
}
json to_json(const diagnostic_msgs::msg::DiagnosticStatus& m)
{
  json values = json::array();
  for (const auto& v : m.values()) {
    values.push_back(to_json(v));
  }
  return {{"level", m.level()}, {"name", m.name()}, {"message", m.message()},
          {"hardware_id", m.hardware_id()}, {"values", values}};
}
json to_json(const diagnostic_msgs::msg::DiagnosticArray& m)
{
  json status = json::array();
  for (const auto& s : m.status()) {
    status.push_back(to_json(s));
  }
  return {{"header", to_json(m.header())}, {"status", status}};
}
json to_json(const px4_msgs::msg::TrajectorySetpoint& m)
{
  return {{"timestamp", j_u64(m.timestamp())}, {"position", j_floats(m.position())},
          {"velocity", j_floats(m.velocity())}, {"acceleration", j_floats(m.acceleration())},
          {"jerk", j_floats(m.jerk())}, {"yaw", j_float(m.yaw())}, {"yawspeed", j_float(m.yawspeed())}};
}
json to_json(const px4_msgs::msg::OffboardControlMode& m)
{
  return {{"timestamp", j_u64(m.timestamp())}, {"position", m.position()}, {"velocity", m.velocity()},
          {"acceleration", m.acceleration()}, {"attitude", m.attitude()}, {"body_rate", m.body_rate()},
          {"thrust_and_torque", m.thrust_and_torque()}, {"direct_actuator", m.direct_actuator()}};
}
json to_json(const px4_msgs::msg::VehicleOdometry& m)
{
  return {{"timestamp", j_u64(m.timestamp())}, {"timestamp_sample", j_u64(m.timestamp_sample())},
          {"pose_frame", m.pose_frame()}, {"position", j_floats(m.position())}, {"q", j_floats(m.q())},
          {"velocity_frame", m.velocity_frame()}, {"velocity", j_floats(m.velocity())},
          {"angular_velocity", j_floats(m.angular_velocity())},
          {"position_variance", j_floats(m.position_variance())},
          {"orientation_variance", j_floats(m.orientation_variance())},
          {"velocity_variance", j_floats(m.velocity_variance())},
          {"reset_counter", m.reset_counter()}, {"quality", m.quality()}};
}
json to_json(const evrace_msgs::msg::TargetGate& m)
{
  return {{"header", to_json(m.header())}, {"window_start", to_json(m.window_start())},
          {"window_events", m.window_events()}, {"gate_visible", m.gate_visible()},
          {"bbox", to_json(m.bbox())}, {"score", j_float(m.score())},
          {"detection_count", m.detection_count()}, {"gate_id", m.gate_id()}, {"state", m.state()},
          {"age_s", j_float(m.age_s())}, {"next_gate_bearing", j_float(m.next_gate_bearing())},
          {"next_gate_distance", j_float(m.next_gate_distance())}};
}
json to_json(const evrace_msgs::msg::RaceStatus& m)
{
  return {{"header", to_json(m.header())}, {"state", m.state()}, {"gate_index", m.gate_index()},
          {"gate_count", m.gate_count()}, {"lap", m.lap()}, {"lap_count", m.lap_count()},
          {"elapsed_s", j_float(m.elapsed_s())}, {"message", m.message()}};
}

json to_json(const px4_msgs::msg::VehicleCommand& m)
{
  return {{"timestamp", j_u64(m.timestamp())},
          {"param1", j_float(m.param1())},
          {"param2", j_float(m.param2())},
          {"param3", j_float(m.param3())},
          {"param4", j_float(m.param4())},
          {"param5", j_float(m.param5())},
          {"param6", j_float(m.param6())},
          {"param7", j_float(m.param7())},
          {"command", m.command()},
          {"target_system", m.target_system()},
          {"target_component", m.target_component()},
          {"source_system", m.source_system()},
          {"source_component", m.source_component()},
          {"confirmation", m.confirmation()},
          {"from_external", m.from_external()}};
}
json to_json(const px4_msgs::msg::VehicleCommandAck& m)
{
  return {{"timestamp", j_u64(m.timestamp())},
          {"command", m.command()},
          {"result", m.result()},
          {"result_param1", m.result_param1()},
          {"result_param2", m.result_param2()},
          {"target_system", m.target_system()},
          {"target_component", m.target_component()},
          {"from_external", m.from_external()}};
}
json to_json(const px4_msgs::msg::VehicleStatus& m)
{
  return {{"timestamp", j_u64(m.timestamp())},
          {"armed_time", j_u64(m.armed_time())},
          {"takeoff_time", j_u64(m.takeoff_time())},
          {"arming_state", m.arming_state()},
          {"latest_arming_reason", m.latest_arming_reason()},
          {"latest_disarming_reason", m.latest_disarming_reason()},
          {"nav_state_timestamp", j_u64(m.nav_state_timestamp())},
          {"nav_state_user_intention", m.nav_state_user_intention()},
          {"nav_state", m.nav_state()},
          {"executor_in_charge", m.executor_in_charge()},
          {"valid_nav_states_mask", m.valid_nav_states_mask()},
          {"can_set_nav_states_mask", m.can_set_nav_states_mask()},
          {"failure_detector_status", m.failure_detector_status()},
          {"hil_state", m.hil_state()},
          {"vehicle_type", m.vehicle_type()},
          {"failsafe", m.failsafe()},
          {"failsafe_and_user_took_over", m.failsafe_and_user_took_over()},
          {"failsafe_defer_state", m.failsafe_defer_state()},
          {"gcs_connection_lost", m.gcs_connection_lost()},
          {"gcs_connection_lost_counter", m.gcs_connection_lost_counter()},
          {"high_latency_data_link_lost", m.high_latency_data_link_lost()},
          {"is_vtol", m.is_vtol()},
          {"is_vtol_tailsitter", m.is_vtol_tailsitter()},
          {"in_transition_mode", m.in_transition_mode()},
          {"in_transition_to_fw", m.in_transition_to_fw()},
          {"system_type", m.system_type()},
          {"system_id", m.system_id()},
          {"component_id", m.component_id()},
          {"safety_button_available", m.safety_button_available()},
          {"safety_off", m.safety_off()},
          {"power_input_valid", m.power_input_valid()},
          {"usb_connected", m.usb_connected()},
          {"open_drone_id_system_present", m.open_drone_id_system_present()},
          {"open_drone_id_system_healthy", m.open_drone_id_system_healthy()},
          {"parachute_system_present", m.parachute_system_present()},
          {"parachute_system_healthy", m.parachute_system_healthy()},
          {"avoidance_system_required", m.avoidance_system_required()},
          {"avoidance_system_valid", m.avoidance_system_valid()},
          {"rc_calibration_in_progress", m.rc_calibration_in_progress()},
          {"calibration_enabled", m.calibration_enabled()},
          {"pre_flight_checks_pass", m.pre_flight_checks_pass()}};
}

// ---- Samples: every field non-default; 64-bit values beyond 2^53, odd lengths for padding ----

builtin_interfaces::msg::Time sample_time(std::int32_t sec, std::uint32_t nanosec)
{
  builtin_interfaces::msg::Time t;
  t.sec(sec);
  t.nanosec(nanosec);
  return t;
}

std_msgs::msg::Header sample_header(std::string frame, std::int32_t sec)
{
  std_msgs::msg::Header h;
  h.stamp(sample_time(sec, 987654321));
  h.frame_id(std::move(frame));
  return h;
}

event_camera_msgs::msg::EventPacket sample_event_packet()
{
  event_camera_msgs::msg::EventPacket m;
  m.header(sample_header("event_camera_optical", 1700000001));
  m.height(720);
  m.width(1280);
  m.seq((std::uint64_t{1} << 60) + 7);
  m.time_base(1700000001123456789ULL);
  m.encoding("evt3");
  m.is_bigendian(true);
  std::vector<std::uint8_t> events(37);
  for (std::size_t i = 0; i < events.size(); ++i) {
    events[i] = static_cast<std::uint8_t>(255 - 7 * i);
  }
  m.events(std::move(events));
  return m;
}

geometry_msgs::msg::Point sample_point()
{
  geometry_msgs::msg::Point p;
  p.x(1.5);
  p.y(-2.25);
  p.z(1e300);
  return p;
}

geometry_msgs::msg::Vector3 sample_vector3(double s)
{
  geometry_msgs::msg::Vector3 v;
  v.x(0.1 * s);
  v.y(-0.2 * s);
  v.z(0.3 * s);
  return v;
}

geometry_msgs::msg::Quaternion sample_quaternion()
{
  geometry_msgs::msg::Quaternion q;
  q.x(0.1);
  q.y(-0.2);
  q.z(0.3);
  q.w(0.9273618495495703);
  return q;
}

geometry_msgs::msg::Pose sample_pose()
{
  geometry_msgs::msg::Pose p;
  p.position(sample_point());
  p.orientation(sample_quaternion());
  return p;
}

std::array<double, 36> sample_covariance(double scale)
{
  std::array<double, 36> c{};
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i] = scale * (static_cast<double>(i) - 17.5);
  }
  return c;
}

geometry_msgs::msg::PoseWithCovariance sample_pose_with_covariance()
{
  geometry_msgs::msg::PoseWithCovariance p;
  p.pose(sample_pose());
  p.covariance(sample_covariance(0.01));
  return p;
}

geometry_msgs::msg::Twist sample_twist()
{
  geometry_msgs::msg::Twist t;
  t.linear(sample_vector3(10.0));
  t.angular(sample_vector3(-3.0));
  return t;
}

geometry_msgs::msg::TwistStamped sample_twist_stamped()
{
  geometry_msgs::msg::TwistStamped t;
  t.header(sample_header("base_link", 12));
  t.twist(sample_twist());
  return t;
}

geometry_msgs::msg::TwistWithCovariance sample_twist_with_covariance()
{
  geometry_msgs::msg::TwistWithCovariance t;
  t.twist(sample_twist());
  t.covariance(sample_covariance(-0.5));
  return t;
}

nav_msgs::msg::Odometry sample_odometry()
{
  nav_msgs::msg::Odometry o;
  o.header(sample_header("odom", 42));
  o.child_frame_id("base_link");
  o.pose(sample_pose_with_covariance());
  o.twist(sample_twist_with_covariance());
  return o;
}

vision_msgs::msg::Point2D sample_point2d(double x, double y)
{
  vision_msgs::msg::Point2D p;
  p.x(x);
  p.y(y);
  return p;
}

vision_msgs::msg::Pose2D sample_pose2d()
{
  vision_msgs::msg::Pose2D p;
  p.position(sample_point2d(321.5, 119.25));
  p.theta(-0.125);
  return p;
}

vision_msgs::msg::BoundingBox2D sample_bbox()
{
  vision_msgs::msg::BoundingBox2D b;
  b.center(sample_pose2d());
  b.size_x(64.5);
  b.size_y(48.0);
  return b;
}

vision_msgs::msg::ObjectHypothesis sample_hypothesis(std::string class_id, double score)
{
  vision_msgs::msg::ObjectHypothesis h;
  h.class_id(std::move(class_id));
  h.score(score);
  return h;
}

vision_msgs::msg::ObjectHypothesisWithPose sample_hypothesis_with_pose()
{
  vision_msgs::msg::ObjectHypothesisWithPose h;
  h.hypothesis(sample_hypothesis("gate", 0.875));
  h.pose(sample_pose_with_covariance());
  return h;
}

vision_msgs::msg::Detection2D sample_detection(int n_results)
{
  vision_msgs::msg::Detection2D d;
  d.header(sample_header("event_camera_optical", 7));
  for (int i = 0; i < n_results; ++i) {
    auto r = sample_hypothesis_with_pose();
    r.hypothesis().score(0.5 + 0.125 * i);
    d.results().push_back(r);
  }
  d.bbox(sample_bbox());
  d.id("det-" + std::to_string(n_results));
  return d;
}

vision_msgs::msg::Detection2DArray sample_detection_array()
{
  vision_msgs::msg::Detection2DArray a;
  a.header(sample_header("event_camera_optical", 8));
  a.detections().push_back(sample_detection(2));
  a.detections().push_back(sample_detection(0));  // an empty sequence inside a sequence
  return a;
}

diagnostic_msgs::msg::KeyValue sample_key_value(std::string key, std::string value)
{
  diagnostic_msgs::msg::KeyValue kv;
  kv.key(std::move(key));
  kv.value(std::move(value));
  return kv;
}

diagnostic_msgs::msg::DiagnosticStatus sample_status(std::uint8_t level)
{
  diagnostic_msgs::msg::DiagnosticStatus s;
  s.level(level);
  s.name("evrace/driver: events");
  s.message("p99 latency 1.8 ms, jitter 40 us");
  s.hardware_id("prophesee-gen3");
  s.values().push_back(sample_key_value("rate_mev_s", "12.5"));
  s.values().push_back(sample_key_value("drops", "3"));
  return s;
}

diagnostic_msgs::msg::DiagnosticArray sample_diagnostic_array()
{
  diagnostic_msgs::msg::DiagnosticArray a;
  a.header(sample_header("evrace", 99));
  a.status().push_back(sample_status(diagnostic_msgs::msg::DiagnosticStatus_Constants::WARN));
  a.status().push_back(sample_status(diagnostic_msgs::msg::DiagnosticStatus_Constants::STALE));
  return a;
}

px4_msgs::msg::TrajectorySetpoint sample_trajectory_setpoint(bool with_nan)
{
  px4_msgs::msg::TrajectorySetpoint t;
  t.timestamp((std::uint64_t{1} << 53) + 1);
  t.position({1.5F, -2.0F, -3.25F});
  t.velocity({0.5F, 0.25F, -0.125F});
  t.acceleration({0.1F, 0.2F, 0.3F});
  t.jerk({-1.0F, 2.0F, -4.0F});
  t.yaw(1.25F);
  t.yawspeed(-0.75F);
  if (with_nan) {
    // PX4: NaN means "not controlled".
    const float nan = std::numeric_limits<float>::quiet_NaN();
    t.position({nan, nan, -3.25F});
    t.acceleration({nan, nan, nan});
    t.yawspeed(nan);
  }
  return t;
}

px4_msgs::msg::OffboardControlMode sample_offboard_control_mode()
{
  px4_msgs::msg::OffboardControlMode m;
  m.timestamp(123456789012345ULL);
  m.position(true);
  m.velocity(true);
  m.acceleration(true);
  m.attitude(true);
  m.body_rate(true);
  m.thrust_and_torque(true);
  m.direct_actuator(true);
  return m;
}

px4_msgs::msg::VehicleOdometry sample_vehicle_odometry()
{
  px4_msgs::msg::VehicleOdometry o;
  o.timestamp(9007199254740993ULL);
  o.timestamp_sample(9007199254740000ULL);
  o.pose_frame(px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_NED);
  o.position({1.0F, 2.0F, -3.0F});
  o.q({0.5F, 0.5F, -0.5F, 0.5F});
  o.velocity_frame(px4_msgs::msg::VehicleOdometry_Constants::VELOCITY_FRAME_BODY_FRD);
  o.velocity({4.0F, -5.0F, 6.0F});
  o.angular_velocity({0.01F, -0.02F, 0.03F});
  o.position_variance({0.1F, 0.2F, 0.3F});
  o.orientation_variance({0.4F, 0.5F, 0.6F});
  o.velocity_variance({0.7F, 0.8F, 0.9F});
  o.reset_counter(3);
  o.quality(-1);
  return o;
}

evrace_msgs::msg::TargetGate sample_target_gate()
{
  evrace_msgs::msg::TargetGate g;
  g.header(sample_header("event_camera_optical", 1700000002));
  g.window_start(sample_time(1700000001, 999000000));
  g.window_events(10000);
  g.gate_visible(true);
  g.bbox(sample_bbox());
  g.score(0.8125F);
  g.detection_count(2);
  g.gate_id(-1);
  g.state(evrace_msgs::msg::TargetGate_Constants::STATE_HOLDING);
  g.age_s(0.375F);
  g.next_gate_bearing(-0.25F);
  g.next_gate_distance(3.5F);
  return g;
}

evrace_msgs::msg::RaceStatus sample_race_status()
{
  evrace_msgs::msg::RaceStatus s;
  s.header(sample_header("map", 1700000003));
  s.state(evrace_msgs::msg::RaceStatus_Constants::STATE_RACING);
  s.gate_index(3);
  s.gate_count(7);
  s.lap(1);
  s.lap_count(2);
  s.elapsed_s(12.345);
  s.message("lap 2 of 2");
  return s;
}

px4_msgs::msg::VehicleCommand sample_vehicle_command()
{
  px4_msgs::msg::VehicleCommand m;
  m.timestamp((std::uint64_t{1} << 53) + 1);
  m.param1(2.25F);
  m.param2(3.25F);
  m.param3(4.25F);
  m.param4(5.25F);
  m.param5(6.0000001);
  m.param6(7.0000001);
  m.param7(8.25F);
  m.command(900027U);
  m.target_system(10);
  m.target_component(11);
  m.source_system(12);
  m.source_component(13000);
  m.confirmation(14);
  m.from_external(true);
  return m;
}

px4_msgs::msg::VehicleCommandAck sample_vehicle_command_ack()
{
  px4_msgs::msg::VehicleCommandAck m;
  m.timestamp((std::uint64_t{1} << 53) + 1);
  m.command(200006U);
  m.result(3);
  m.result_param1(4);
  m.result_param2(-500015);
  m.target_system(6);
  m.target_component(7000);
  m.from_external(true);
  return m;
}

px4_msgs::msg::VehicleStatus sample_vehicle_status()
{
  px4_msgs::msg::VehicleStatus m;
  m.timestamp((std::uint64_t{1} << 53) + 1);
  m.armed_time((std::uint64_t{1} << 53) + 2);
  m.takeoff_time((std::uint64_t{1} << 53) + 3);
  m.arming_state(4);
  m.latest_arming_reason(5);
  m.latest_disarming_reason(6);
  m.nav_state_timestamp((std::uint64_t{1} << 53) + 7);
  m.nav_state_user_intention(8);
  m.nav_state(9);
  m.executor_in_charge(10);
  m.valid_nav_states_mask(1100033U);
  m.can_set_nav_states_mask(1200036U);
  m.failure_detector_status(13000);
  m.hil_state(14);
  m.vehicle_type(15);
  m.failsafe(true);
  m.failsafe_and_user_took_over(true);
  m.failsafe_defer_state(18);
  m.gcs_connection_lost(true);
  m.gcs_connection_lost_counter(20);
  m.high_latency_data_link_lost(true);
  m.is_vtol(true);
  m.is_vtol_tailsitter(true);
  m.in_transition_mode(true);
  m.in_transition_to_fw(true);
  m.system_type(26);
  m.system_id(27);
  m.component_id(28);
  m.safety_button_available(true);
  m.safety_off(true);
  m.power_input_valid(true);
  m.usb_connected(true);
  m.open_drone_id_system_present(true);
  m.open_drone_id_system_healthy(true);
  m.parachute_system_present(true);
  m.parachute_system_healthy(true);
  m.avoidance_system_required(true);
  m.avoidance_system_valid(true);
  m.rc_calibration_in_progress(true);
  m.calibration_enabled(true);
  m.pre_flight_checks_pass(true);
  return m;
}

template <class PubSub, class T>
TypeCase make_case(std::string ros_type, std::string variant, std::function<T()> make)
{
  TypeCase c;
  c.ros_type = ros_type;
  std::string label = ros_type;
  const auto slash = label.find("/msg/");
  label.replace(slash, 5, "__");
  c.label = variant.empty() ? label : label + "__" + variant;
  c.dds_name = PubSub().getName();
  c.sample_cdr = [make] { return serialize<PubSub>(make()); };
  c.sample_json = [make] { return to_json(make()); };
  c.round_trip_error = [make]() -> std::string {
    const T sample = make();
    const auto bytes = serialize<PubSub>(sample);
    T back;
    if (!deserialize<PubSub>(bytes, back)) {
      return "deserialize rejected the serialised sample";
    }
    // A sample holding NaN never equals itself: then the bytes alone must agree.
    const bool comparable = sample == sample;
    if (comparable && !(back == sample)) {
      return "deserialised value differs from the sample";
    }
    if (serialize<PubSub>(back) != bytes) {
      return "re-serialised bytes differ from the first serialisation";
    }
    return "";
  };
  c.accepts = [](const std::vector<std::uint8_t>& bytes) {
    T out;
    return deserialize<PubSub>(bytes, out);
  };
  return c;
}

}  // namespace

const std::vector<TypeCase>& all_type_cases()
{
  using namespace builtin_interfaces::msg;
  static const std::vector<TypeCase> cases{
      make_case<TimePubSubType, Time>("builtin_interfaces/msg/Time", "",
                                      [] { return sample_time(-1700000000, 999999999); }),
      make_case<std_msgs::msg::HeaderPubSubType, std_msgs::msg::Header>(
          "std_msgs/msg/Header", "", [] { return sample_header("cam", 5); }),
      make_case<event_camera_msgs::msg::EventPacketPubSubType, event_camera_msgs::msg::EventPacket>(
          "event_camera_msgs/msg/EventPacket", "", sample_event_packet),
      make_case<geometry_msgs::msg::PointPubSubType, geometry_msgs::msg::Point>(
          "geometry_msgs/msg/Point", "", sample_point),
      make_case<geometry_msgs::msg::QuaternionPubSubType, geometry_msgs::msg::Quaternion>(
          "geometry_msgs/msg/Quaternion", "", sample_quaternion),
      make_case<geometry_msgs::msg::PosePubSubType, geometry_msgs::msg::Pose>(
          "geometry_msgs/msg/Pose", "", sample_pose),
      make_case<geometry_msgs::msg::PoseWithCovariancePubSubType, geometry_msgs::msg::PoseWithCovariance>(
          "geometry_msgs/msg/PoseWithCovariance", "", sample_pose_with_covariance),
      make_case<geometry_msgs::msg::Vector3PubSubType, geometry_msgs::msg::Vector3>(
          "geometry_msgs/msg/Vector3", "", [] { return sample_vector3(7.0); }),
      make_case<geometry_msgs::msg::TwistPubSubType, geometry_msgs::msg::Twist>(
          "geometry_msgs/msg/Twist", "", sample_twist),
      make_case<geometry_msgs::msg::TwistStampedPubSubType, geometry_msgs::msg::TwistStamped>(
          "geometry_msgs/msg/TwistStamped", "", sample_twist_stamped),
      make_case<geometry_msgs::msg::TwistWithCovariancePubSubType, geometry_msgs::msg::TwistWithCovariance>(
          "geometry_msgs/msg/TwistWithCovariance", "", sample_twist_with_covariance),
      make_case<nav_msgs::msg::OdometryPubSubType, nav_msgs::msg::Odometry>(
          "nav_msgs/msg/Odometry", "", sample_odometry),
      make_case<vision_msgs::msg::Point2DPubSubType, vision_msgs::msg::Point2D>(
          "vision_msgs/msg/Point2D", "", [] { return sample_point2d(-1.0, 2.5); }),
      make_case<vision_msgs::msg::Pose2DPubSubType, vision_msgs::msg::Pose2D>(
          "vision_msgs/msg/Pose2D", "", sample_pose2d),
      make_case<vision_msgs::msg::BoundingBox2DPubSubType, vision_msgs::msg::BoundingBox2D>(
          "vision_msgs/msg/BoundingBox2D", "", sample_bbox),
      make_case<vision_msgs::msg::ObjectHypothesisPubSubType, vision_msgs::msg::ObjectHypothesis>(
          "vision_msgs/msg/ObjectHypothesis", "", [] { return sample_hypothesis("gate", 0.75); }),
      make_case<vision_msgs::msg::ObjectHypothesisWithPosePubSubType,
                vision_msgs::msg::ObjectHypothesisWithPose>(
          "vision_msgs/msg/ObjectHypothesisWithPose", "", sample_hypothesis_with_pose),
      make_case<vision_msgs::msg::Detection2DPubSubType, vision_msgs::msg::Detection2D>(
          "vision_msgs/msg/Detection2D", "", [] { return sample_detection(3); }),
      make_case<vision_msgs::msg::Detection2DArrayPubSubType, vision_msgs::msg::Detection2DArray>(
          "vision_msgs/msg/Detection2DArray", "", sample_detection_array),
      make_case<diagnostic_msgs::msg::KeyValuePubSubType, diagnostic_msgs::msg::KeyValue>(
          "diagnostic_msgs/msg/KeyValue", "", [] { return sample_key_value("k", "v"); }),
      make_case<diagnostic_msgs::msg::DiagnosticStatusPubSubType, diagnostic_msgs::msg::DiagnosticStatus>(
          "diagnostic_msgs/msg/DiagnosticStatus", "",
          [] { return sample_status(diagnostic_msgs::msg::DiagnosticStatus_Constants::ERROR); }),
      make_case<diagnostic_msgs::msg::DiagnosticArrayPubSubType, diagnostic_msgs::msg::DiagnosticArray>(
          "diagnostic_msgs/msg/DiagnosticArray", "", sample_diagnostic_array),
      make_case<px4_msgs::msg::TrajectorySetpointPubSubType, px4_msgs::msg::TrajectorySetpoint>(
          "px4_msgs/msg/TrajectorySetpoint", "", [] { return sample_trajectory_setpoint(false); }),
      make_case<px4_msgs::msg::OffboardControlModePubSubType, px4_msgs::msg::OffboardControlMode>(
          "px4_msgs/msg/OffboardControlMode", "", sample_offboard_control_mode),
      make_case<px4_msgs::msg::VehicleOdometryPubSubType, px4_msgs::msg::VehicleOdometry>(
          "px4_msgs/msg/VehicleOdometry", "", sample_vehicle_odometry),
      make_case<evrace_msgs::msg::TargetGatePubSubType, evrace_msgs::msg::TargetGate>(
          "evrace_msgs/msg/TargetGate", "", sample_target_gate),
      make_case<evrace_msgs::msg::RaceStatusPubSubType, evrace_msgs::msg::RaceStatus>(
          "evrace_msgs/msg/RaceStatus", "", sample_race_status),
      make_case<px4_msgs::msg::VehicleCommandPubSubType, px4_msgs::msg::VehicleCommand>(
          "px4_msgs/msg/VehicleCommand", "", sample_vehicle_command),
      make_case<px4_msgs::msg::VehicleCommandAckPubSubType, px4_msgs::msg::VehicleCommandAck>(
          "px4_msgs/msg/VehicleCommandAck", "", sample_vehicle_command_ack),
      make_case<px4_msgs::msg::VehicleStatusPubSubType, px4_msgs::msg::VehicleStatus>(
          "px4_msgs/msg/VehicleStatus", "", sample_vehicle_status),
      // Variants.
      make_case<diagnostic_msgs::msg::KeyValuePubSubType, diagnostic_msgs::msg::KeyValue>(
          "diagnostic_msgs/msg/KeyValue", "utf8",  // ROS 2 strings are UTF-8: length counts bytes
          [] { return sample_key_value("jitter", "40 \xc2\xb5s \xe2\x89\xa4 1 ms"); }),
      make_case<px4_msgs::msg::TrajectorySetpointPubSubType, px4_msgs::msg::TrajectorySetpoint>(
          "px4_msgs/msg/TrajectorySetpoint", "nan", [] { return sample_trajectory_setpoint(true); }),
  };
  return cases;
}

}  // namespace evrace::msgs::test
