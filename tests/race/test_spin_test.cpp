// The spin test (spin_test.hpp): the drone turning in place in front of one gate; presentations
// (sweeps of the gate through the view) found from the window truth, scored per gate source.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "evrace/race/spin_test.hpp"

namespace evrace::race {
namespace {

class NoGates : public GateSource {
 public:
  std::vector<planner::GateBox> detect(const detector::WindowJob& /*window*/) override {
    ++windows;
    return {};
  }
  std::string name() const override { return "none"; }
  uint64_t windows = 0;
};

SpinConfig fast_spin(int presentations) {
  SpinConfig c;
  c.yaw_rate = 3.0;  // a turn in 2.1 s
  c.presentations = presentations;
  return c;
}

TEST(SpinTest, GivenTheOracle_WhenSpunAtOneRadPerSecond_ThenEveryPresentationIsDetected) {
  SpinConfig c;
  c.yaw_rate = 1.0;
  c.light = 1.0;
  c.presentations = 2;
  OracleGates oracle;
  const SpinResult r = run_spin_test(c, oracle);
  EXPECT_FALSE(r.time_limit_reached);
  EXPECT_EQ(r.gate_source, "oracle");
  EXPECT_EQ(r.presentations, 2);
  EXPECT_EQ(r.detected, 2);
  EXPECT_DOUBLE_EQ(r.success_rate, 1.0);
  ASSERT_EQ(r.details.size(), 2u);
  for (const SpinPresentation& p : r.details) {
    EXPECT_TRUE(p.detected);
    EXPECT_EQ(p.hit_windows, p.windows);
    EXPECT_GT(p.best_iou, 0.99);
    EXPECT_GT(p.mean_width_px, 100);  // 1.9 m at 3 m with a 60 deg lens: ~130 px
    EXPECT_LT(p.mean_width_px, 160);
  }
  EXPECT_EQ(r.false_windows, 0u);
  EXPECT_GT(r.windows_without_gate, 0u);  // most of a turn sees no gate
}

TEST(SpinTest, GivenASourceWithNoBoxes_WhenSpun_ThenNoPresentationIsDetected) {
  NoGates none;
  const SpinResult r = run_spin_test(fast_spin(2), none);
  EXPECT_EQ(r.presentations, 2);
  EXPECT_EQ(r.detected, 0);
  EXPECT_DOUBLE_EQ(r.success_rate, 0.0);
  EXPECT_EQ(none.windows, r.windows);  // every window was run
  EXPECT_EQ(r.detected_boxes, 0u);
  for (const SpinPresentation& p : r.details) EXPECT_EQ(p.best_iou, 0.0);
}

TEST(SpinTest, GivenAShortRun_WhenSpun_ThenOnePresentationPerTurnAtTheGatesBearing) {
  // Given 3 presentations at 3 rad/s (a turn in 2.09 s), the first starting ~0.1 rad after the
  // gate's edge enters the view.
  NoGates none;
  const SpinResult r = run_spin_test(fast_spin(3), none);
  ASSERT_EQ(r.presentations, 3);
  ASSERT_EQ(r.details.size(), 3u);
  const double turn_s = 2 * std::numbers::pi / 3.0;
  for (size_t i = 0; i < r.details.size(); ++i) {
    const SpinPresentation& p = r.details[i];
    EXPECT_EQ(p.index, static_cast<int>(i));
    EXPECT_GT(p.windows, 3u);
    // The gate is wholly in view for 60 deg - 35 deg of yaw (~0.43 rad: ~0.14 s at 3 rad/s).
    EXPECT_NEAR(p.end_s - p.start_s, 0.43 / 3.0, 0.03) << i;
    if (i > 0) {
      EXPECT_NEAR(p.start_s - r.details[i - 1].start_s, turn_s, 0.02) << i;
    }
    // It enters at the left edge: fully in when its far edge is 30 deg - 17.6 deg left of the axis.
    const double yaw = std::remainder(p.yaw_start, 2 * std::numbers::pi);
    EXPECT_NEAR(yaw, -0.216, 0.03) << i;
  }
  // The first sweep is whole: it starts 0.1 rad before the gate's edge enters (30 + 17.6 deg off
  // the axis) and is fully in view 60 deg (the view) later.
  EXPECT_NEAR(r.details[0].start_s, (0.5236 + 0.3067 + 0.1 - 0.216) / 3.0, 0.02);
  EXPECT_FALSE(r.time_limit_reached);
  EXPECT_LT(r.sim_time_s, 3 * turn_s);
}

TEST(SpinTest, GivenTooShortATimeLimit_WhenSpun_ThenTheLimitIsReported) {
  SpinConfig c = fast_spin(5);
  c.time_limit_s = 1.0;
  NoGates none;
  const SpinResult r = run_spin_test(c, none);
  EXPECT_TRUE(r.time_limit_reached);
  EXPECT_EQ(r.presentations, 1);
  EXPECT_NEAR(r.sim_time_s, 1.0, 0.01);
}

TEST(SpinTest, GivenTheSameConfigAndSeed_WhenSpunTwice_ThenTheSameResult) {
  SpinConfig c = fast_spin(1);
  c.light = 0.4;
  c.seed = 7;
  OracleGates a, b;
  const SpinResult x = run_spin_test(c, a), y = run_spin_test(c, b);
  EXPECT_EQ(x.events, y.events);
  EXPECT_EQ(x.windows, y.windows);
  EXPECT_EQ(x.presentations, y.presentations);
  EXPECT_EQ(x.detected, y.detected);
  ASSERT_EQ(x.details.size(), y.details.size());
  for (size_t i = 0; i < x.details.size(); ++i) {
    EXPECT_EQ(x.details[i].start_s, y.details[i].start_s);
    EXPECT_EQ(x.details[i].windows, y.details[i].windows);
    EXPECT_EQ(x.details[i].best_iou, y.details[i].best_iou);
  }
  // Another seed: other noise, other events.
  c.seed = 8;
  OracleGates d;
  EXPECT_NE(run_spin_test(c, d).events, x.events);
}

TEST(SpinTest, GivenABadConfiguration_WhenRun_ThenTheFieldIsNamed) {
  NoGates none;
  SpinConfig c;
  c.yaw_rate = 0;
  EXPECT_THROW(
      {
        try {
          run_spin_test(c, none);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("yaw_rate"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  c = SpinConfig{};
  c.distance_m = 1.5;  // the 1.9 m frame cannot fit the 50 deg vertical view
  EXPECT_THROW(run_spin_test(c, none), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::race
