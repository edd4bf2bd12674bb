// The race planner's state machine (race_planner.hpp) on scripted detections: the paper's
// largest box after confirmation, association, hold, passage, laps; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "evrace/planner/race_planner.hpp"

namespace evrace::planner {
namespace {

constexpr int64_t kMs = 1'000'000;

PlannerParams params(uint32_t gates = 2, uint32_t laps = 1) {
  PlannerParams p;
  p.gate_count = gates;
  p.laps = laps;
  return p;
}

GateBox box(double cx, double cy, double w, double h, double score = 0.9) { return {cx, cy, w, h, score}; }

// Feeds the same boxes every 30 ms from t0 for `windows` windows; returns the last decision and
// the next time.
TargetDecision feed(RacePlanner& p, int64_t& t, int windows, const std::vector<GateBox>& boxes) {
  TargetDecision d;
  for (int i = 0; i < windows; ++i, t += 30 * kMs) d = p.on_window(t, boxes);
  return d;
}

TEST(RacePlanner, GivenSeveralBoxes_WhenConfirmed_ThenTheLargestIsTheTarget) {
  RacePlanner p(params());
  int64_t t = 0;
  const std::vector<GateBox> boxes = {box(50, 50, 20, 20), box(150, 100, 60, 50), box(200, 40, 30, 30)};
  TargetDecision d = feed(p, t, 2, boxes);
  EXPECT_EQ(d.state, TargetState::Searching);  // 2 of 3 confirming windows
  EXPECT_EQ(d.detection_count, 3u);
  d = feed(p, t, 1, boxes);
  ASSERT_EQ(d.state, TargetState::Tracking);
  EXPECT_EQ(d.target->cx, 150);
  EXPECT_EQ(p.counters().acquisitions, 1u);
}

TEST(RacePlanner, GivenAFlickeringFalseBox_WhenNotConfirmed_ThenNeverChosen) {
  RacePlanner p(params());
  int64_t t = 0;
  for (int i = 0; i < 10; ++i) {
    const std::vector<GateBox> boxes =
        i % 2 ? std::vector<GateBox>{box(40, 40, 30, 30)} : std::vector<GateBox>{box(180, 120, 30, 30)};
    EXPECT_EQ(feed(p, t, 1, boxes).state, TargetState::Searching) << i;
  }
  EXPECT_EQ(p.counters().acquisitions, 0u);
}

TEST(RacePlanner, GivenATarget_WhenALargerBoxAppears_ThenTheAssociatedGateStays) {
  RacePlanner p(params());
  int64_t t = 0;
  feed(p, t, 3, {box(100, 90, 40, 40)});
  // The target moves a little and grows; a larger box appears elsewhere.
  const TargetDecision d = feed(p, t, 1, {box(106, 92, 44, 44), box(30, 30, 80, 80)});
  ASSERT_EQ(d.state, TargetState::Tracking);
  EXPECT_EQ(d.target->cx, 106);
}

TEST(RacePlanner, GivenACloseTargetThatLeavesTheView_WhenHeld_ThenPassedAfterHoldS) {
  RacePlanner p(params(2, 1));
  int64_t t = 0;
  feed(p, t, 3, {box(120, 90, 200, 150)});  // close: 0.69 of the image
  // Gone, while a small far box (the next gate) shows up: held, not associated (area ratio).
  TargetDecision d = feed(p, t, 10, {box(125, 90, 30, 30)});
  EXPECT_EQ(d.state, TargetState::Holding);
  EXPECT_EQ(d.target->w, 200);  // the last box, unchanged
  EXPECT_NEAR(d.age_s, 0.30, 1e-9);
  d = feed(p, t, 24, {box(125, 90, 30, 30)});  // past hold_s = 1 s
  EXPECT_EQ(d.state, TargetState::Passed);
  EXPECT_EQ(d.gate_index, 1u);
  EXPECT_EQ(d.gates_passed, 1u);
  d = feed(p, t, 3, {box(125, 90, 30, 30)});
  EXPECT_EQ(d.state, TargetState::Tracking);  // the next gate, confirmed
  EXPECT_EQ(d.target->w, 30);
}

TEST(RacePlanner, GivenAFarTargetThatVanishes_WhenLostS_ThenDroppedWithoutPassage) {
  RacePlanner p(params());
  int64_t t = 0;
  feed(p, t, 3, {box(100, 90, 30, 30)});
  TargetDecision d = feed(p, t, 10, {});
  EXPECT_EQ(d.state, TargetState::Holding);
  d = feed(p, t, 10, {});
  EXPECT_EQ(d.state, TargetState::Searching);
  EXPECT_EQ(d.gates_passed, 0u);
  EXPECT_EQ(p.counters().drops, 1u);
}

TEST(RacePlanner, GivenEveryGateOfEveryLap_WhenPassed_ThenLapsCountAndTheRaceFinishes) {
  RacePlanner p(params(2, 2));
  int64_t t = 0;
  TargetDecision d;
  for (int gate = 0; gate < 4; ++gate) {
    feed(p, t, 3, {box(120, 90, 220, 170)});
    d = feed(p, t, 40, {});
    EXPECT_EQ(d.gates_passed, static_cast<uint32_t>(gate + 1));
  }
  EXPECT_EQ(d.lap, 2u);
  EXPECT_EQ(d.gate_index, 0u);
  EXPECT_TRUE(d.finished);
  d = feed(p, t, 5, {box(120, 90, 220, 170)});
  EXPECT_EQ(d.state, TargetState::Searching);  // nothing more to fly to
  EXPECT_EQ(d.gates_passed, 4u);
}

TEST(RacePlanner, GivenGarbageBoxes_WhenReceived_ThenRejectedCountedAndNeverChosen) {
  RacePlanner p(params());
  int64_t t = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<GateBox> bad = {box(nan, 50, 20, 20), box(100, 50, -5, 20), box(100, 50, 1e6, 20),
                                    box(-10, 50, 20, 20), box(100, 500, 20, 20), box(100, 50, 20, 20, 1.5),
                                    box(100, 50, 20, std::numeric_limits<double>::infinity())};
  const TargetDecision d = feed(p, t, 5, bad);
  EXPECT_EQ(d.state, TargetState::Searching);
  EXPECT_EQ(d.detection_count, 0u);
  EXPECT_EQ(p.counters().rejected_boxes, 35u);
}

TEST(RacePlanner, GivenTimeGoingBackwards_WhenAWindowComes_ThenRejectedAndTheLastDecisionKept) {
  RacePlanner p(params());
  int64_t t = 0;
  const TargetDecision before = feed(p, t, 3, {box(100, 90, 30, 30)});
  const TargetDecision d = p.on_window(before.t_ns - kMs, {});
  EXPECT_EQ(d.state, TargetState::Tracking);
  EXPECT_EQ(d.t_ns, before.t_ns);
  EXPECT_EQ(p.counters().rejected_windows, 1u);
}

TEST(RacePlanner, GivenBadParams_WhenBuilt_ThenTheFieldAndValueAreNamed) {
  PlannerParams p;
  p.hold_s = -1;
  try {
    RacePlanner planner(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hold_s = -1"), std::string::npos) << e.what();
  }
  p = {};
  p.gate_count = 0;
  EXPECT_THROW(RacePlanner{p}, std::invalid_argument);
}

}  // namespace
}  // namespace evrace::planner
