// The image-based controller (control_law.hpp) against a fake clock: the paper's law exactly,
// saturation, acceleration limits, the failsafe timings, and garbage never becoming a setpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "evrace/controller/control_law.hpp"
#include "evrace/controller/controller_params.hpp"
#include "evrace/core/params.hpp"

namespace evrace::controller {
namespace {

constexpr int64_t kMs = 1'000'000;

ControlParams fast_params() {
  ControlParams p;
  p.max_accel = 1e6;  // no ramp: the law itself is visible at once
  return p;
}

// Detections with a target every 10 ms from t0 to t1 (inclusive), the setpoint after each.
Setpoint track(ImageBasedController& c, int64_t t0, int64_t t1, double x, double y) {
  Setpoint s;
  for (int64_t t = t0; t <= t1; t += 10 * kMs) {
    c.on_target(t, x, y);
    s = c.update(t);
  }
  return s;
}

TEST(ControlLaw, GivenATarget_WhenTracking_ThenThePapersLawInTheBodyFrame) {
  ControlParams p = fast_params();
  p.k_yaw = 0;  // the paper's law: no yaw term
  ImageBasedController c(p);
  // Gate right of and above the centre (120, 90): move right (y < 0) and up (z > 0).
  const Setpoint s = track(c, 0, 100 * kMs, 150, 70);
  EXPECT_EQ(s.mode, Mode::Track);
  EXPECT_DOUBLE_EQ(s.vx, 1.0);
  EXPECT_DOUBLE_EQ(s.vy, 0.01 * (120 - 150));
  EXPECT_DOUBLE_EQ(s.vz, 0.01 * (90 - 70));
  EXPECT_DOUBLE_EQ(s.yaw_rate, 0.0);  // the paper has no yaw term
}

TEST(ControlLaw, GivenATargetFarOff_WhenTracking_ThenEachAxisSaturates) {
  ControlParams p = fast_params();
  p.k_lat = p.k_ver = 0.1;
  ImageBasedController c(p);
  const Setpoint s = track(c, 0, 50 * kMs, 0, 180);
  EXPECT_DOUBLE_EQ(s.vy, p.max_lateral);    // 0.1 * 120 = 12 m/s wanted
  EXPECT_DOUBLE_EQ(s.vz, -p.max_vertical);  // 0.1 * -90
}

TEST(ControlLaw, GivenAStep_WhenUpdated_ThenNoAxisChangesFasterThanMaxAccel) {
  ControlParams p;
  p.max_accel = 2.0;
  ImageBasedController c(p);
  Setpoint s = c.update(0);
  EXPECT_DOUBLE_EQ(s.vx, 0.0);  // at rest before the first target
  double previous = 0.0;
  for (int64_t t = 10 * kMs; t <= 1000 * kMs; t += 10 * kMs) {
    c.on_target(t, 120, 90);
    s = c.update(t);
    EXPECT_LE(s.vx - previous, 2.0 * 0.01 + 1e-12) << t;
    previous = s.vx;
  }
  EXPECT_DOUBLE_EQ(s.vx, 1.0);  // reached after 0.5 s
}

TEST(ControlLaw, GivenAYawGain_WhenTheGateIsRight_ThenTheYawRateTurnsRight) {
  ControlParams p = fast_params();
  p.k_yaw = 0.02;
  ImageBasedController c(p);
  const Setpoint s = track(c, 0, 50 * kMs, 200, 90);
  EXPECT_DOUBLE_EQ(s.yaw_rate, -p.max_yaw_rate);  // 0.02 * -80 = -1.6, saturated at 1
}

TEST(Failsafe, GivenAGatePassed_WhenNoNewTarget_ThenSearchAtOnceUntilATargetComes) {
  ImageBasedController c(fast_params());
  track(c, 0, 100 * kMs, 120, 90);
  c.on_gate_passed(110 * kMs);
  Setpoint s = c.update(120 * kMs);  // long before search_after_s
  EXPECT_EQ(s.mode, Mode::Search);
  EXPECT_DOUBLE_EQ(s.vx, c.params().search_speed);
  s = track(c, 130 * kMs, 150 * kMs, 120, 90);
  EXPECT_EQ(s.mode, Mode::Track);
}

TEST(Failsafe, GivenAMapBearing_WhenSearching_ThenTurnTowardItWithinTheSearchRate) {
  ImageBasedController c(fast_params());
  track(c, 0, 100 * kMs, 120, 90);
  c.on_gate_passed(110 * kMs);
  EXPECT_DOUBLE_EQ(c.update(115 * kMs).yaw_rate, c.params().search_yaw_rate);  // no bearing: the fixed turn
  ASSERT_TRUE(c.on_search_bearing(120 * kMs, 0.2));  // the next gate 0.2 rad to the right
  Setpoint s = c.update(120 * kMs);
  EXPECT_EQ(s.mode, Mode::Search);
  EXPECT_NEAR(s.yaw_rate, -c.params().k_search_yaw * 0.2, 1e-12);  // FLU: right is negative
  ASSERT_TRUE(c.on_search_bearing(130 * kMs, -2.5));  // far to the left: saturated
  EXPECT_NEAR(c.update(130 * kMs).yaw_rate, std::abs(c.params().search_yaw_rate), 1e-12);
  EXPECT_FALSE(c.on_search_bearing(140 * kMs, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(c.on_search_bearing(140 * kMs, 7.0));
  EXPECT_EQ(c.counters().rejected_targets, 2u);
  s = track(c, 150 * kMs, 170 * kMs, 120, 90);  // tracking: the image steers, not the map
  EXPECT_EQ(s.mode, Mode::Track);
  EXPECT_DOUBLE_EQ(s.yaw_rate, 0.0);
}

TEST(ControlLaw, GivenAMapDistance_WhenNearTheGate_ThenForwardAtMostTheApproachSpeed) {
  ControlParams p = fast_params();
  p.v_long = 2.0;
  ImageBasedController c(p);
  EXPECT_DOUBLE_EQ(track(c, 0, 50 * kMs, 120, 90).vx, 2.0);  // no map: the paper's v_long
  ASSERT_TRUE(c.on_gate_distance(60 * kMs, 6.0));
  EXPECT_DOUBLE_EQ(track(c, 60 * kMs, 100 * kMs, 120, 90).vx, 2.0);  // far
  ASSERT_TRUE(c.on_gate_distance(110 * kMs, 2.0));
  EXPECT_DOUBLE_EQ(track(c, 110 * kMs, 150 * kMs, 120, 90).vx, p.approach_speed);  // near
  EXPECT_FALSE(c.on_gate_distance(160 * kMs, -1.0));
  EXPECT_FALSE(c.on_gate_distance(160 * kMs, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(c.counters().rejected_targets, 2u);
  p.v_long = 1.0;  // slower than approach_speed: approach_fraction of it
  ImageBasedController slow(p);
  slow.on_gate_distance(0, 1.0);
  EXPECT_DOUBLE_EQ(track(slow, 0, 50 * kMs, 120, 90).vx, p.approach_fraction * 1.0);
  p.v_long = 2.0;
  p.approach_speed = 0;  // off
  ImageBasedController off(p);
  off.on_gate_distance(0, 1.0);
  EXPECT_DOUBLE_EQ(track(off, 0, 50 * kMs, 120, 90).vx, 2.0);
}

TEST(Failsafe, GivenNoTargetButFreshDetections_WhenTimePasses_ThenSearchThenLandLatched) {
  ImageBasedController c(fast_params());  // search after 1 s, land after 10 s
  track(c, 0, 100 * kMs, 120, 90);
  Setpoint s;
  int64_t t = 110 * kMs;
  for (; t < 100 * kMs + 1000 * kMs; t += 10 * kMs) {
    c.on_detections(t);  // messages keep coming, no gate in them
    s = c.update(t);
    ASSERT_EQ(s.mode, Mode::Track) << t;  // the last target holds for search_after_s
  }
  c.on_detections(t);
  s = c.update(t);
  EXPECT_EQ(s.mode, Mode::Search);
  EXPECT_DOUBLE_EQ(s.vx, 0.3);
  EXPECT_DOUBLE_EQ(s.yaw_rate, c.params().search_yaw_rate);
  for (; t < 100 * kMs + 10'000 * kMs; t += 10 * kMs) {
    c.on_detections(t);
    ASSERT_EQ(c.update(t).mode, Mode::Search) << t;
  }
  c.on_detections(t);
  EXPECT_EQ(c.update(t).mode, Mode::Land);
  // A gate seen again does not undo a landing.
  c.on_target(t + 10 * kMs, 120, 90);
  EXPECT_EQ(c.update(t + 10 * kMs).mode, Mode::Land);
}

TEST(Failsafe, GivenDetectionsStopOrLivelinessLost_WhenUpdated_ThenHoverUntilTheyComeBack) {
  ImageBasedController c(fast_params());  // stale after 0.25 s
  track(c, 0, 100 * kMs, 120, 90);
  EXPECT_EQ(c.update(340 * kMs).mode, Mode::Track);  // 0.24 s since the last message
  const Setpoint s = c.update(350 * kMs);
  EXPECT_EQ(s.mode, Mode::Hover);
  EXPECT_DOUBLE_EQ(s.vx, 0.0);
  EXPECT_EQ(track(c, 360 * kMs, 400 * kMs, 120, 90).mode, Mode::Track);
  c.on_detections_lost(405 * kMs);
  EXPECT_EQ(c.update(410 * kMs).mode, Mode::Hover);  // at once, not after stale_after_s
  EXPECT_EQ(track(c, 420 * kMs, 450 * kMs, 120, 90).mode, Mode::Track);
}

TEST(Failsafe, GivenNoDetectionEver_WhenUpdated_ThenHover) {
  ImageBasedController c(fast_params());
  EXPECT_EQ(c.update(0).mode, Mode::Hover);
  EXPECT_EQ(c.update(500 * kMs).mode, Mode::Hover);
}

TEST(BadInput, GivenGarbageTargets_WhenReceived_ThenRejectedCountedAndNeverASetpoint) {
  ImageBasedController c(fast_params());
  const Setpoint good = track(c, 0, 100 * kMs, 130, 80);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(c.on_target(110 * kMs, nan, 80));
  EXPECT_FALSE(c.on_target(110 * kMs, 130, inf));
  EXPECT_FALSE(c.on_target(110 * kMs, -1, 80));
  EXPECT_FALSE(c.on_target(110 * kMs, 241, 80));
  EXPECT_FALSE(c.on_target(110 * kMs, 130, 1e9));
  EXPECT_FALSE(c.on_target(50 * kMs, 10, 10));  // time going backwards
  EXPECT_EQ(c.counters().rejected_targets, 6u);
  const Setpoint s = c.update(110 * kMs);
  EXPECT_DOUBLE_EQ(s.vy, good.vy);  // still the last good target
  EXPECT_DOUBLE_EQ(s.vz, good.vz);
  EXPECT_EQ(c.update(105 * kMs).t_ns, 110 * kMs);  // an update back in time returns the last one
  EXPECT_EQ(c.counters().rejected_updates, 1u);
}

TEST(ControlParams, GivenBadValues_WhenValidatedOrLoaded_ThenTheErrorNamesTheKeyAndValue) {
  ControlParams p;
  p.land_after_s = 0.5;  // before search_after_s = 1
  EXPECT_THROW(validate(p), std::invalid_argument);
  try {
    load_controller_params("", {"land_after_s:=0.5"});
    FAIL() << "no error";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("land_after_s = 0.5"), std::string::npos) << e.what();
  }
  try {
    load_controller_params("", {"v_long:=-1"});
    FAIL() << "no error";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("v_long"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(load_controller_params("", {"k_lat:=0.02"}).k_lat, 0.02);
}

}  // namespace
}  // namespace evrace::controller
