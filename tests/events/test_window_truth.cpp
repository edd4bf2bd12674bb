// The truth of a window (SPEC.md section 5): the boxes at the window's middle time, never only
// the ticks inside the window; each track interpolated between the ticks around the middle.

#include <gtest/gtest.h>

#include <vector>

#include "evrace/events/window_truth.hpp"

namespace evrace::events {
namespace {

Box box_at(uint64_t t, float x, uint32_t track = 0) {
  Box b;
  b.t_us = t;
  b.x = x;
  b.y = 10;
  b.w = 20;
  b.h = 30;
  b.track_id = track;
  return b;
}

LabelRule rule(LabelPolicy policy, int64_t period_us) {
  LabelRule r;
  r.policy = policy;
  r.period_us = period_us;
  return r;
}

TEST(LabelPeriod, GivenTicksWithGaps_WhenMeasured_ThenTheSmallestGapBetweenDistinctTicks) {
  const std::vector<Box> boxes{box_at(0, 1), box_at(0, 2), box_at(10'000, 1), box_at(40'000, 1), box_at(50'000, 1)};
  EXPECT_EQ(label_period_us(boxes), 10'000);
  EXPECT_EQ(label_period_us(std::vector<Box>{box_at(7, 1), box_at(7, 2)}), 0);
  EXPECT_EQ(label_period_us({}), 0);
}

// The defect: a 6 ms window between two 10 ms ticks held no tick and was labelled empty.
TEST(WindowTruth, GivenAWindowShorterThanTheTickPeriodBetweenTwoTicks_WhenLabelled_ThenTheGateIsThere) {
  const std::vector<Box> boxes{box_at(0, 100, 1), box_at(10'000, 110, 1), box_at(20'000, 120, 1)};
  // Window [11,000, 17,000]: middle 14,000, no tick inside.
  for (LabelPolicy p : {LabelPolicy::Nearest, LabelPolicy::Interpolate}) {
    const std::vector<Box> truth = window_truth(boxes, 11'000, 17'000, rule(p, 10'000));
    ASSERT_EQ(truth.size(), 1u) << label_policy_name(p);
  }
  EXPECT_FLOAT_EQ(window_truth(boxes, 11'000, 17'000, rule(LabelPolicy::Nearest, 10'000))[0].x, 110);
  const Box mid = window_truth(boxes, 11'000, 17'000, rule(LabelPolicy::Interpolate, 10'000))[0];
  EXPECT_FLOAT_EQ(mid.x, 114);  // 40 % of the way from 110 to 120
  EXPECT_EQ(mid.t_us, 14'000u);
  EXPECT_EQ(mid.track_id, 1u);
  // The old rule, kept for re-scoring old numbers, labels it empty.
  EXPECT_TRUE(window_truth(boxes, 11'000, 17'000, rule(LabelPolicy::Inside, 10'000)).empty());
}

TEST(WindowTruth, GivenTicksInsideTheWindow_WhenLabelledByTheOldRule_ThenOnlyTheTickNearestTheMiddle) {
  const std::vector<Box> boxes{box_at(50, 1), box_at(100, 2), box_at(140, 3), box_at(140, 4), box_at(190, 5),
                               box_at(260, 6)};
  const std::vector<Box> truth = window_truth(boxes, 100, 200, rule(LabelPolicy::Inside, 10));
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_FLOAT_EQ(truth[0].x, 3);
  EXPECT_FLOAT_EQ(truth[1].x, 4);
}

TEST(WindowTruth, GivenEquallyNearTicks_WhenLabelledByNearest_ThenTheEarlierWins) {
  const std::vector<Box> boxes{box_at(100, 1), box_at(200, 2)};
  for (LabelPolicy p : {LabelPolicy::Nearest, LabelPolicy::Inside}) {
    const std::vector<Box> truth = window_truth(boxes, 100, 200, rule(p, 100));
    ASSERT_EQ(truth.size(), 1u);
    EXPECT_FLOAT_EQ(truth[0].x, 1);
  }
}

// A gap in the box file is a tick with no gate in view: a window there stays empty.
TEST(WindowTruth, GivenNoTickWithinHalfAPeriodOfTheMiddle_WhenLabelled_ThenEmpty) {
  const std::vector<Box> boxes{box_at(0, 1, 1), box_at(10'000, 2, 1), box_at(50'000, 3, 1)};
  for (LabelPolicy p : {LabelPolicy::Nearest, LabelPolicy::Interpolate}) {
    EXPECT_TRUE(window_truth(boxes, 27'000, 33'000, rule(p, 10'000)).empty()) << label_policy_name(p);
    // Just past the last tick but within half a period: the last tick.
    EXPECT_EQ(window_truth(boxes, 51'000, 54'000, rule(p, 10'000)).size(), 1u) << label_policy_name(p);
    EXPECT_TRUE(window_truth(boxes, 54'000, 58'000, rule(p, 10'000)).empty()) << label_policy_name(p);
  }
}

TEST(WindowTruth, GivenATrackEnteringTheView_WhenInterpolated_ThenItCountsOnlyFromTheNearerTick) {
  // Track 2 appears at 10,000; track 1 is in both ticks.
  const std::vector<Box> boxes{box_at(0, 100, 1), box_at(10'000, 110, 1), box_at(10'000, 50, 2)};
  const std::vector<Box> early = window_truth(boxes, 1'000, 5'000, rule(LabelPolicy::Interpolate, 10'000));
  ASSERT_EQ(early.size(), 1u);  // middle 3,000: nearer to 0, where track 2 is not yet in view
  EXPECT_FLOAT_EQ(early[0].x, 103);
  const std::vector<Box> late = window_truth(boxes, 6'000, 8'000, rule(LabelPolicy::Interpolate, 10'000));
  ASSERT_EQ(late.size(), 2u);
  EXPECT_FLOAT_EQ(late[0].x, 107);
  EXPECT_FLOAT_EQ(late[1].x, 50);
}

TEST(WindowTruth, GivenARepeatedTrackId_WhenInterpolated_ThenThoseBoxesComeFromTheNearerTickUnchanged) {
  const std::vector<Box> boxes{box_at(0, 100, 0), box_at(0, 200, 0), box_at(10'000, 110, 0), box_at(10'000, 210, 0)};
  const std::vector<Box> truth = window_truth(boxes, 1'000, 3'000, rule(LabelPolicy::Interpolate, 10'000));
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_FLOAT_EQ(truth[0].x, 100);
  EXPECT_FLOAT_EQ(truth[1].x, 200);
}

TEST(WindowTruth, GivenMoreBoxesThanTheCap_WhenLabelled_ThenCapped) {
  std::vector<Box> many;
  for (uint32_t i = 0; i < 20; ++i) many.push_back(box_at(150, 1, i));
  for (LabelPolicy p : {LabelPolicy::Nearest, LabelPolicy::Interpolate, LabelPolicy::Inside}) {
    EXPECT_EQ(window_truth(many, 100, 200, rule(p, 0)).size(), 15u);
  }
}

TEST(LabelPolicy, GivenEachName_WhenParsed_ThenRoundTrips) {
  for (LabelPolicy p : {LabelPolicy::Nearest, LabelPolicy::Interpolate, LabelPolicy::Inside}) {
    EXPECT_EQ(parse_label_policy(label_policy_name(p)), p);
  }
  EXPECT_FALSE(parse_label_policy("middle").has_value());
}

}  // namespace
}  // namespace evrace::events
