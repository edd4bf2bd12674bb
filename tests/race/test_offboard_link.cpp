// The controller's PX4 offboard link (offboard_link.hpp) against the PX4 emulator: the heartbeat
// on every tick at the tick rate, no mode or arm request before the preflight stream, then
// offboard + arm, take-off, the body setpoint in NED, land; the frame conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "evrace/controller/offboard_link.hpp"
#include "evrace/flightsim/multicopter.hpp"
#include "evrace/flightsim/px4_emulator.hpp"

namespace evrace::race {
namespace {

namespace px4 = core::px4;
using controller::FlightPhase;

TEST(OffboardFrames, GivenBodyVelocities_WhenRotated_ThenNedByTheHeading) {
  // Heading north (0): forward = north, left = west (-east), up = -down.
  auto v = controller::flu_velocity_to_ned(1, 2, 3, 0.0);
  EXPECT_NEAR(v[0], 1, 1e-6);
  EXPECT_NEAR(v[1], -2, 1e-6);
  EXPECT_NEAR(v[2], -3, 1e-6);
  // Heading east (pi/2): forward = east, left = north.
  v = controller::flu_velocity_to_ned(1, 2, 0, std::numbers::pi / 2);
  EXPECT_NEAR(v[0], 2, 1e-6);
  EXPECT_NEAR(v[1], 1, 1e-6);
}

struct Loop {
  flightsim::Multicopter copter{{}, {}};
  flightsim::Px4Emulator px4;
  controller::OffboardLink link;
  std::vector<px4::VehicleCommand> commands;
  uint64_t heartbeats = 0;

  // 50 Hz ticks and 500 Hz physics for `seconds`, the body setpoint fixed.
  void run(uint64_t& t_us, double seconds, const controller::Setpoint& body = {}) {
    const uint64_t end = t_us + static_cast<uint64_t>(seconds * 1e6);
    for (; t_us < end; t_us += 2000) {
      if (t_us % 20000 == 0) {
        link.on_odometry(flightsim::odometry_message(copter.state(), copter.pose(), t_us), t_us);
        link.on_status(px4.status(t_us));
        const controller::OffboardOutputs out = link.tick(t_us, body);
        px4.on_offboard_control_mode(out.heartbeat, t_us);
        ++heartbeats;
        EXPECT_TRUE(out.heartbeat.velocity);
        px4.on_trajectory_setpoint(out.setpoint, t_us);
        for (const auto& c : out.commands) {
          commands.push_back(c);
          EXPECT_EQ(px4.on_vehicle_command(c, t_us, copter.state().on_ground).result, px4::kResultAccepted);
        }
      }
      copter.step(0.002, px4.update(t_us, copter.state()));
    }
  }
};

TEST(OffboardLink, GivenTheEmulator_WhenStarted_ThenPreflightOffboardArmTakeoffRacingLanding) {
  Loop loop;
  uint64_t t = 0;
  loop.link.start(0);
  loop.run(t, 0.98);
  EXPECT_TRUE(loop.commands.empty());  // heartbeat stream first (preflight_s 1 s)
  EXPECT_EQ(loop.heartbeats, 49u);     // every tick: 50 Hz
  loop.run(t, 0.1);
  ASSERT_EQ(loop.commands.size(), 2u);
  EXPECT_EQ(loop.commands[0].command, px4::kCmdDoSetMode);
  EXPECT_EQ(loop.commands[0].param1, 1.0f);
  EXPECT_EQ(loop.commands[0].param2, 6.0f);  // PX4_CUSTOM_MAIN_MODE_OFFBOARD
  EXPECT_EQ(loop.commands[1].command, px4::kCmdComponentArmDisarm);
  EXPECT_EQ(loop.commands[1].param1, 1.0f);
  EXPECT_EQ(loop.commands[1].target_system, 1);
  EXPECT_TRUE(loop.commands[1].from_external);
  loop.run(t, 0.1);
  EXPECT_EQ(loop.link.phase(), FlightPhase::Takeoff);
  loop.run(t, 3.0);
  EXPECT_EQ(loop.link.phase(), FlightPhase::Racing);
  EXPECT_GE(loop.copter.state().position.z(), 1.5);
  EXPECT_LT(loop.copter.state().position.z(), 1.9);

  // Racing: 1 m/s forward in the body frame; the start heading is 0 in ENU (east): NED yaw pi/2.
  controller::Setpoint forward;
  forward.mode = controller::Mode::Track;
  forward.vx = 1.0;
  loop.run(t, 4.0, forward);
  EXPECT_NEAR(loop.copter.state().velocity.x(), 1.0, 0.02);  // east
  EXPECT_NEAR(loop.copter.state().velocity.y(), 0.0, 1e-6);

  loop.link.land(t);
  loop.run(t, 5.0);
  EXPECT_EQ(loop.commands.back().command, px4::kCmdNavLand);
  EXPECT_EQ(loop.link.phase(), FlightPhase::Landed);
  EXPECT_FALSE(loop.px4.armed());
  EXPECT_TRUE(loop.copter.state().on_ground);
}

TEST(OffboardLink, GivenNoOdometry_WhenRacing_ThenZeroVelocityNotAGuessedRotation) {
  controller::OffboardLink link;
  controller::Setpoint forward;
  forward.vx = 1.0;
  const auto out = link.tick(0, forward);  // Idle: nothing asked
  EXPECT_EQ(out.setpoint.velocity[0], 0.0f);
  EXPECT_TRUE(out.commands.empty());
  controller::OffboardLinkParams bad;
  bad.retry_s = 0;
  EXPECT_THROW(controller::OffboardLink{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace evrace::race
