// ControllerNode over DDS against a scripted PX4 (the PX4 conformance checks): the offboard
// heartbeat streams before any command and well above PX4's 2 Hz, DO_SET_MODE and ARM carry
// PX4's fields, and the body-frame law reaches /fmu/in/trajectory_setpoint rotated to NED with the
// odometry's heading; /controller/cmd_vel carries the FLU setpoint. PX4's best-effort /fmu/out/*
// writers match the node's readers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "evrace/controller/controller_node.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/px4_interface.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/core/time_msg.hpp"

namespace evrace::controller {
namespace {

namespace px4 = core::px4;
using namespace std::chrono_literals;

core::ParticipantOptions participant(const std::string& name) {
  core::ParticipantOptions o;
  o.node_name = name;
  o.domain_id = 1 + static_cast<int>((::getpid() + 163) % 230);
  o.profiles_file = EVRACE_QOS_FILE;
  return o;
}

// PX4's side: /fmu/out/* best effort writers, /fmu/in/* best effort readers.
struct FakePx4 {
  core::Participant p{participant("px4")};
  core::Publisher<px4_msgs::msg::VehicleStatusPubSubType> status{p, "/fmu/out/vehicle_status",
                                                                 core::profiles::sensor_writer};
  core::Publisher<px4_msgs::msg::VehicleOdometryPubSubType> odometry{p, "/fmu/out/vehicle_odometry",
                                                                     core::profiles::sensor_writer};
  std::mutex mutex;
  std::vector<int64_t> heartbeat_ns;
  std::vector<px4_msgs::msg::VehicleCommand> commands;
  std::vector<px4_msgs::msg::TrajectorySetpoint> setpoints;
  core::Subscriber<px4_msgs::msg::OffboardControlModePubSubType> heartbeat_sub{
      p, "/fmu/in/offboard_control_mode",
      [this](px4_msgs::msg::OffboardControlMode& m) {
        std::lock_guard lock(mutex);
        if (m.velocity() && !m.position()) heartbeat_ns.push_back(core::monotonic_ns());
      },
      core::profiles::sensor_reader};
  core::Subscriber<px4_msgs::msg::VehicleCommandPubSubType> command_sub{
      p, "/fmu/in/vehicle_command",
      [this](px4_msgs::msg::VehicleCommand& m) {
        std::lock_guard lock(mutex);
        commands.push_back(m);
      },
      core::profiles::sensor_reader};
  core::Subscriber<px4_msgs::msg::TrajectorySetpointPubSubType> setpoint_sub{
      p, "/fmu/in/trajectory_setpoint",
      [this](px4_msgs::msg::TrajectorySetpoint& m) {
        std::lock_guard lock(mutex);
        setpoints.push_back(m);
      },
      core::profiles::sensor_reader};

  void send_status(uint8_t nav, uint8_t arming) {
    px4_msgs::msg::VehicleStatus s;
    s.nav_state(nav);
    s.arming_state(arming);
    status.publish(s);
  }
  void send_odometry(float down_m, float yaw_ned) {
    px4_msgs::msg::VehicleOdometry o;
    o.pose_frame(px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_NED);
    o.velocity_frame(px4_msgs::msg::VehicleOdometry_Constants::VELOCITY_FRAME_NED);
    o.position({0, 0, down_m});
    o.q({std::cos(yaw_ned / 2), 0, 0, std::sin(yaw_ned / 2)});
    odometry.publish(o);
  }
};

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = 10s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return pred();
}

// PX4's status and odometry every 20 ms from a thread, from what the test sets in `state`.
struct ScriptedFlight {
  struct State {
    std::atomic<float> down{0.0F}, yaw{0.0F};
    std::atomic<uint8_t> nav{px4::kNavStatePosctl}, arming{px4::kArmingStateDisarmed};
  };
  explicit ScriptedFlight(FakePx4& px4)
      : stream_([this, &px4] {
          while (!stop_) {
            px4.send_status(state.nav, state.arming);
            px4.send_odometry(state.down, state.yaw);
            std::this_thread::sleep_for(20ms);
          }
        }) {}
  ~ScriptedFlight() { stop(); }
  void stop() {
    stop_ = true;
    if (stream_.joinable()) stream_.join();
  }
  // Accepts offboard and arming once asked, then reports the vehicle above the take-off height.
  bool to_racing(const ControllerNode& node, FakePx4& px4) {
    const bool asked = eventually([&] {
      std::lock_guard lock(px4.mutex);
      return px4.commands.size() >= 2;
    });
    state.nav = px4::kNavStateOffboard;
    state.arming = px4::kArmingStateArmed;
    if (!asked || !eventually([&] { return node.counters().phase == FlightPhase::Takeoff; })) return false;
    state.down = -1.5F;
    return eventually([&] { return node.counters().phase == FlightPhase::Racing; });
  }

  State state;

 private:
  std::atomic<bool> stop_{false};
  std::thread stream_;  // last: started once the rest exists
};

evrace_msgs::msg::TargetGate tracking_target(double centre_x) {
  evrace_msgs::msg::TargetGate t;
  t.header().stamp(core::to_time_msg(core::now_ns()));
  t.state(evrace_msgs::msg::TargetGate_Constants::STATE_TRACKING);
  t.gate_visible(true);
  t.bbox().center().position().x(centre_x);  // I_cx = 120
  t.bbox().center().position().y(90);
  t.bbox().size_x(40);
  t.bbox().size_y(40);
  t.next_gate_bearing(std::numeric_limits<float>::quiet_NaN());
  return t;
}

TEST(ControllerNode, GivenTargetsStop_WhenTheTopicsDeadlinePasses_ThenHoverBeforeTheLawsOwnTimer) {
  ControllerNodeParams params;
  params.offboard.preflight_s = 0.3;
  params.offboard.takeoff_height_m = 1.0;
  params.law.stale_after_s = 30.0;   // the law's own staleness timer: far off
  params.law.search_after_s = 30.0;  // and no search: the target stays "recent" for the law
  params.law.land_after_s = 60.0;
  ControllerNode node(params, participant("controller"));
  FakePx4 px4;
  core::Participant planner(participant("planner"));
  core::Publisher<evrace_msgs::msg::TargetGatePubSubType> target_pub(planner, "/planner/target");
  node.start();
  ASSERT_TRUE(px4.heartbeat_sub.wait_for_matched(1, 10s));
  ASSERT_TRUE(target_pub.wait_for_matched(1, 10s)) << "the deadline QoS of writer and reader must match";
  ScriptedFlight flight(px4);
  ASSERT_TRUE(flight.to_racing(node, px4));
  auto forward = [&] {
    std::lock_guard lock(px4.mutex);
    return px4.setpoints.back().velocity()[0];
  };
  ASSERT_TRUE(eventually([&] {
    target_pub.publish(tracking_target(120));
    return forward() > 0.5F;
  }));
  EXPECT_EQ(node.counters().deadline_missed, 0u);
  // The planner stays matched (no liveliness loss) but sends nothing: the 250 ms deadline of
  // /planner/target (params/qos) passes, and the law hovers long before stale_after_s.
  const int64_t silent_from = core::monotonic_ns();
  ASSERT_TRUE(eventually([&] { return node.counters().deadline_missed > 0 && forward() < 0.05F; }, 5s));
  EXPECT_LT(core::monotonic_ns() - silent_from, 5'000'000'000);
  EXPECT_EQ(node.counters().liveliness_lost, 0u);
  // Targets again: flying again.
  ASSERT_TRUE(eventually([&] {
    target_pub.publish(tracking_target(120));
    return forward() > 0.5F;
  }));
  flight.stop();
  node.stop();
}

TEST(ControllerNode, GivenAWriterWithoutADeadline_WhenItOffersTargets_ThenTheQosDoesNotMatch) {
  ControllerNode node(ControllerNodeParams{}, participant("controller"));
  core::Participant planner(participant("planner"));
  // The plain ROS default profile (no deadline, i.e. infinite), as a ROS 2 node would offer.
  core::Publisher<evrace_msgs::msg::TargetGatePubSubType> plain(
      planner, "/planner/target", core::profiles::default_writer, core::QosLookup::fallback_only);
  node.start();
  EXPECT_TRUE(eventually([&] { return node.target_incompatible_qos() > 0; }));
  EXPECT_EQ(plain.matched(), 0);
  node.stop();
}

TEST(ControllerNode, GivenAScriptedPx4_WhenRacing_ThenHeartbeatCommandsAndNedSetpointsAsPx4Expects) {
  ControllerNodeParams params;
  params.offboard.preflight_s = 0.3;
  params.offboard.takeoff_height_m = 1.0;
  params.law.k_yaw = 0;  // the paper's law: the lateral axis alone shows the rotation
  ControllerNode node(params, participant("controller"));
  FakePx4 px4;
  core::Participant planner(participant("planner"));
  core::Publisher<evrace_msgs::msg::TargetGatePubSubType> target_pub(planner, "/planner/target");
  std::mutex mutex;
  std::vector<geometry_msgs::msg::TwistStamped> twists;
  core::Subscriber<geometry_msgs::msg::TwistStampedPubSubType> twist_sub(
      planner, "/controller/cmd_vel", [&](geometry_msgs::msg::TwistStamped& m) {
        std::lock_guard lock(mutex);
        twists.push_back(m);
      });
  node.start();
  ASSERT_TRUE(px4.heartbeat_sub.wait_for_matched(1, 10s));
  ASSERT_TRUE(px4.status.wait_for_matched(1, 10s));
  ASSERT_TRUE(px4.odometry.wait_for_matched(1, 10s));

  // PX4 reports position control, disarmed, on the ground; its odometry streams from here on.
  ScriptedFlight flight(px4);
  auto& [down, yaw, nav, arming] = flight.state;

  // Offboard and arm requests, after a heartbeat stream of preflight_s.
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(px4.mutex);
    return px4.commands.size() >= 2;
  }));
  {
    std::lock_guard lock(px4.mutex);
    ASSERT_GE(px4.heartbeat_ns.size(), 5u) << "the heartbeat must stream before offboard is asked for";
    const auto& mode = px4.commands[0];
    EXPECT_EQ(mode.command(), px4::kCmdDoSetMode);
    EXPECT_FLOAT_EQ(mode.param1(), 1.0F);  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    EXPECT_FLOAT_EQ(mode.param2(), 6.0F);  // PX4_CUSTOM_MAIN_MODE_OFFBOARD
    EXPECT_EQ(mode.target_system(), 1);
    EXPECT_EQ(mode.target_component(), 1);
    EXPECT_TRUE(mode.from_external());
    const auto& arm = px4.commands[1];
    EXPECT_EQ(arm.command(), px4::kCmdComponentArmDisarm);
    EXPECT_FLOAT_EQ(arm.param1(), 1.0F);
    // Heartbeat rate: PX4 leaves offboard below 2 Hz; at rate_hz 50 no gap comes near 0.5 s.
    for (size_t i = 1; i < px4.heartbeat_ns.size(); ++i) {
      EXPECT_LT(px4.heartbeat_ns[i] - px4.heartbeat_ns[i - 1], 250'000'000) << "heartbeat gap at " << i;
    }
  }

  // PX4 accepts; the vehicle climbs past the take-off height: the law flies.
  nav = px4::kNavStateOffboard;
  arming = px4::kArmingStateArmed;
  ASSERT_TRUE(eventually([&] { return node.counters().phase == FlightPhase::Takeoff; }));
  down = -1.5F;
  ASSERT_TRUE(eventually([&] { return node.counters().phase == FlightPhase::Racing; }));

  // A gate right of the image centre, heading north: forward = north, "go right" = east.
  auto send_target = [&] { return target_pub.publish(tracking_target(200)); };
  auto last_setpoint = [&] {
    std::lock_guard lock(px4.mutex);
    return px4.setpoints.back();
  };
  ASSERT_TRUE(eventually([&] {
    send_target();
    const auto sp = last_setpoint();
    return sp.velocity()[0] > 0.5F && sp.velocity()[1] > 0.2F;
  })) << "north " << last_setpoint().velocity()[0] << " east " << last_setpoint().velocity()[1];
  EXPECT_TRUE(std::isnan(last_setpoint().position()[0])) << "position must be uncontrolled (NaN)";
  EXPECT_NEAR(last_setpoint().velocity()[2], 0.0F, 1e-3F);  // gate at the centre row

  // Heading east (yaw 90 deg NED): forward = east, "go right" = south.
  yaw = static_cast<float>(M_PI / 2);
  ASSERT_TRUE(eventually([&] {
    send_target();
    const auto sp = last_setpoint();
    return sp.velocity()[1] > 0.5F && sp.velocity()[0] < -0.2F;
  })) << "north " << last_setpoint().velocity()[0] << " east " << last_setpoint().velocity()[1];
  {
    std::lock_guard lock(mutex);
    ASSERT_FALSE(twists.empty());
    EXPECT_GT(twists.back().twist().linear().x(), 0.5);   // FLU forward
    EXPECT_LT(twists.back().twist().linear().y(), -0.2);  // FLU right
    EXPECT_EQ(twists.back().header().frame_id(), "base_link");
  }
  flight.stop();
  node.stop();
  const ControllerNodeCounters c = node.counters();
  EXPECT_GT(c.targets, 0u);
  EXPECT_EQ(c.rejected_odometry, 0u);
  EXPECT_EQ(c.publish_failures, 0u);
}

TEST(ControllerNode, GivenOdometryInAnotherFrame_WhenReceived_ThenRejectedAndCounted) {
  ControllerNodeParams params;
  ControllerNode node(params, participant("controller"));
  core::Participant p(participant("px4"));
  core::Publisher<px4_msgs::msg::VehicleOdometryPubSubType> odometry(p, "/fmu/out/vehicle_odometry",
                                                                    core::profiles::sensor_writer);
  node.start();
  ASSERT_TRUE(odometry.wait_for_matched(1, 10s));
  px4_msgs::msg::VehicleOdometry o;
  o.pose_frame(px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_FRD);
  ASSERT_TRUE(eventually([&] {
    odometry.publish(o);
    return node.counters().rejected_odometry > 0;
  }));
  node.stop();
  EXPECT_EQ(node.counters().odometry, 0u);
}

}  // namespace
}  // namespace evrace::controller
