// The PX4 emulator's offboard rules (px4_emulator.hpp) and its frames: no offboard without the
// heartbeat, arming, setpoints flown in ENU, heartbeat loss -> Hold, land -> disarm on touchdown.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "evrace/controller/offboard_link.hpp"
#include "evrace/flightsim/px4_emulator.hpp"

namespace evrace::flightsim {
namespace {

namespace px4 = core::px4;

px4::VehicleCommand cmd(uint32_t id, float p1 = 0, float p2 = 0, float p3 = 0) {
  px4::VehicleCommand c;
  c.command = id;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = p3;
  return c;
}

px4::OffboardControlMode velocity_heartbeat() {
  px4::OffboardControlMode m;
  m.velocity = true;
  return m;
}

MulticopterState airborne() {
  MulticopterState s;
  s.position = {1, 1, 2};
  s.on_ground = false;
  return s;
}

TEST(Px4Emulator, GivenNoHeartbeat_WhenOffboardIsAsked_ThenDenied_AndWithItAccepted) {
  Px4Emulator e;
  const auto denied = e.on_vehicle_command(cmd(px4::kCmdDoSetMode, 1, 6), 1'000'000, true);
  EXPECT_EQ(denied.result, px4::kResultDenied);
  EXPECT_NE(e.nav_state(), px4::kNavStateOffboard);
  e.on_offboard_control_mode(velocity_heartbeat(), 1'100'000);
  EXPECT_EQ(e.on_vehicle_command(cmd(px4::kCmdDoSetMode, 1, 6), 1'200'000, true).result,
            px4::kResultAccepted);
  EXPECT_EQ(e.nav_state(), px4::kNavStateOffboard);
  // A heartbeat older than 0.5 s does not count as a signal.
  Px4Emulator late;
  late.on_offboard_control_mode(velocity_heartbeat(), 0);
  EXPECT_EQ(late.on_vehicle_command(cmd(px4::kCmdDoSetMode, 1, 6), 600'000, true).result,
            px4::kResultDenied);
}

TEST(Px4Emulator, GivenOffboardAndArmed_WhenASetpointComes_ThenItIsFlownInEnu) {
  Px4Emulator e;
  e.on_offboard_control_mode(velocity_heartbeat(), 0);
  e.on_vehicle_command(cmd(px4::kCmdDoSetMode, 1, 6), 0, true);
  EXPECT_EQ(e.on_vehicle_command(cmd(px4::kCmdComponentArmDisarm, 1), 0, true).result,
            px4::kResultAccepted);
  px4::TrajectorySetpoint sp;
  sp.velocity = {1.0f, 2.0f, -0.5f};  // north, east, down
  sp.yawspeed = 0.3f;                 // about down: clockwise from above
  e.on_trajectory_setpoint(sp, 10'000);
  const VelocityCommand c = e.update(20'000, airborne());
  EXPECT_TRUE(c.thrust);
  EXPECT_EQ(c.velocity, Eigen::Vector3d(2.0, 1.0, 0.5));  // east, north, up
  EXPECT_FALSE(c.yaw.has_value());
  EXPECT_NEAR(c.yaw_rate, -0.3, 1e-7);  // counter-clockwise positive
  // A stale setpoint (> 0.5 s) is not flown.
  e.on_offboard_control_mode(velocity_heartbeat(), 600'000);
  EXPECT_EQ(e.update(700'000, airborne()).velocity, Eigen::Vector3d::Zero());
}

TEST(Px4Emulator, GivenOffboard_WhenTheHeartbeatStops_ThenHoldAfterComOfLossT) {
  Px4Emulator e;
  e.on_offboard_control_mode(velocity_heartbeat(), 0);
  e.on_vehicle_command(cmd(px4::kCmdDoSetMode, 1, 6), 0, true);
  e.on_vehicle_command(cmd(px4::kCmdComponentArmDisarm, 1), 0, true);
  e.update(900'000, airborne());
  EXPECT_EQ(e.nav_state(), px4::kNavStateOffboard);
  e.update(1'100'000, airborne());
  EXPECT_EQ(e.nav_state(), px4::kNavStateAutoLoiter);
  EXPECT_EQ(e.counters().offboard_losses, 1u);
}

TEST(Px4Emulator, GivenLand_WhenTouchingDown_ThenDisarmed_AndDisarmInTheAirIsDenied) {
  Px4Emulator e;
  e.on_vehicle_command(cmd(px4::kCmdComponentArmDisarm, 1), 0, true);
  EXPECT_EQ(e.on_vehicle_command(cmd(px4::kCmdComponentArmDisarm, 0), 0, false).result,
            px4::kResultDenied);
  e.on_vehicle_command(cmd(px4::kCmdNavLand), 0, false);
  const VelocityCommand down = e.update(10'000, airborne());
  EXPECT_NEAR(down.velocity.z(), -0.7, 1e-12);
  MulticopterState landed;
  e.update(20'000, landed);
  EXPECT_FALSE(e.armed());
  EXPECT_EQ(e.status(20'000).arming_state, px4::kArmingStateDisarmed);
  EXPECT_EQ(e.on_vehicle_command(cmd(12345), 0, true).result, px4::kResultUnsupported);
}

TEST(Px4Emulator, GivenGarbageSetpoints_WhenReceived_ThenRejectedAndCounted) {
  Px4Emulator e;
  px4::TrajectorySetpoint sp;  // velocity NaN: nothing to fly in velocity control
  e.on_trajectory_setpoint(sp, 0);
  sp.velocity = {0, 0, 0};
  sp.yaw = INFINITY;
  e.on_trajectory_setpoint(sp, 0);
  EXPECT_EQ(e.counters().rejected_setpoints, 2u);
  EXPECT_EQ(e.counters().setpoints, 0u);
}

TEST(Px4Frames, GivenAPose_WhenPublishedAsOdometry_ThenNedAndTheHeadingRoundTrips) {
  for (double yaw_enu : {0.0, 0.5, 2.0, -1.0, 3.1}) {
    MulticopterState s = airborne();
    s.yaw = yaw_enu;
    s.velocity = {1, 2, 3};
    const sim::Pose pose = sim::pose_from_ypr(s.position, yaw_enu, 0.1, -0.05);
    const px4::VehicleOdometry o = odometry_message(s, pose, 5);
    EXPECT_FLOAT_EQ(o.position[0], 1.0f);   // north = y
    EXPECT_FLOAT_EQ(o.position[2], -2.0f);  // down = -z
    EXPECT_FLOAT_EQ(o.velocity[0], 2.0f);
    EXPECT_FLOAT_EQ(o.velocity[1], 1.0f);
    EXPECT_FLOAT_EQ(o.velocity[2], -3.0f);
    EXPECT_NEAR(controller::yaw_from_quaternion(o.q), enu_yaw_to_ned(yaw_enu), 1e-5) << yaw_enu;
  }
  EXPECT_NEAR(ned_yaw_to_enu(0.0), std::numbers::pi / 2, 1e-12);  // north = +y in ENU
  EXPECT_NEAR(enu_yaw_to_ned(ned_yaw_to_enu(1.234)), 1.234, 1e-12);
}

}  // namespace
}  // namespace evrace::flightsim
