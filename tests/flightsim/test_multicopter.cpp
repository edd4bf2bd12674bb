// The velocity-loop model (multicopter.hpp): first-order response with PX4's gain, the
// acceleration and velocity limits, the floor, no thrust when disarmed, the tilt of the pose.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "evrace/flightsim/multicopter.hpp"

namespace evrace::flightsim {
namespace {

MulticopterState hovering() {
  MulticopterState s;
  s.position = {5, 5, 1.5};
  s.on_ground = false;
  return s;
}

void fly(Multicopter& m, const VelocityCommand& c, double seconds, double dt = 0.001) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds / dt)); ++i) m.step(dt, c);
}

TEST(Multicopter, GivenASmallStep_WhenFlown_ThenAFirstOrderLagWithPx4sGain) {
  Multicopter m({}, hovering());
  VelocityCommand c;
  c.velocity = {1, 0, 0};  // 1.8 m/s^2 needed at first: under the 3 m/s^2 limit
  fly(m, c, 1.0 / 1.8);    // one time constant
  EXPECT_NEAR(m.state().velocity.x(), 1 - std::exp(-1.0), 0.01);
  fly(m, c, 5.0);
  EXPECT_NEAR(m.state().velocity.x(), 1.0, 1e-3);
  EXPECT_NEAR(m.state().position.z(), 1.5, 1e-9);  // height held
}

TEST(Multicopter, GivenALargeStep_WhenFlown_ThenTheAccelerationIsLimited) {
  Multicopter m({}, hovering());
  VelocityCommand c;
  c.velocity = {0, 20, 0};  // also above MPC_XY_VEL_MAX (12)
  fly(m, c, 1.0);
  EXPECT_NEAR(m.state().velocity.y(), 3.0, 1e-6);  // MPC_ACC_HOR_MAX * 1 s
  fly(m, c, 30.0);
  EXPECT_NEAR(m.state().velocity.y(), 12.0, 1e-3);
  c.velocity = {0, 0, -5};  // descent limited to MPC_Z_VEL_MAX_DN
  Multicopter d({}, hovering());
  fly(d, c, 0.2);
  EXPECT_LT(d.state().velocity.z(), 0.0);
  EXPECT_GE(d.state().velocity.z(), -0.2 * 3.0 - 1e-9);  // MPC_ACC_DOWN_MAX
}

TEST(Multicopter, GivenTheFloor_WhenAskedDown_ThenItStaysOnIt_AndDisarmedItFalls) {
  MulticopterState ground;
  Multicopter m({}, ground);
  VelocityCommand down;
  down.velocity = {0.5, 0, -1};
  fly(m, down, 1.0);
  EXPECT_EQ(m.state().position, Eigen::Vector3d::Zero());
  EXPECT_TRUE(m.state().on_ground);

  Multicopter air({}, hovering());
  VelocityCommand off;
  off.thrust = false;
  fly(air, off, 0.3);
  EXPECT_NEAR(air.state().position.z(), 1.5 - 0.5 * 9.81 * 0.09, 0.01);
}

TEST(Multicopter, GivenAYawRate_WhenFlown_ThenLimitedAndWrapped) {
  Multicopter m({}, hovering());
  VelocityCommand c;
  c.yaw_rate = 5.0;  // above MPC_YAWRAUTO_MAX
  fly(m, c, 1.0);
  EXPECT_NEAR(m.state().yaw, 0.785, 1e-6);
  c.yaw = -3.0;      // the short way round: through pi
  fly(m, c, 10.0);
  EXPECT_NEAR(m.state().yaw, -3.0, 1e-6);
}

TEST(Multicopter, GivenForwardAcceleration_WhenPosed_ThenTheNosePitchesDown) {
  Multicopter m({}, hovering());
  VelocityCommand c;
  c.velocity = {1, 0, 0};
  m.step(0.01, c);
  const sim::Pose p = m.pose();
  const Eigen::Vector3d body_up = p.rotation.col(2);
  EXPECT_GT(body_up.x(), 0.1);  // thrust tilted forward
  EXPECT_NEAR(std::atan2(body_up.x(), body_up.z()), std::atan2(1.8, 9.81), 1e-6);
  EXPECT_NEAR(body_up.y(), 0.0, 1e-9);
}

TEST(Multicopter, GivenBadParams_WhenBuilt_ThenTheFieldIsNamed) {
  VelocityLoopParams p;
  p.k_xy = -1;
  try {
    Multicopter m(p, hovering());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k_xy = -1"), std::string::npos) << e.what();
  }
  p = {};
  p.tilt_max_deg = 90;
  EXPECT_THROW(Multicopter(p, hovering()), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::flightsim
