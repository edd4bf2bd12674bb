// The demo's truth rule (tools/demo_truth.hpp): nearest label tick, ties to the earlier one,
// unknown future and forgotten past; greedy IoU 0.5 matching into TP / FP / missed.
#include <gtest/gtest.h>

#include <vector>

#include "demo_truth.hpp"

namespace evrace::tools::demo {
namespace {

events::Box box_at(uint64_t t_us, float x, float y, float w = 40, float h = 40) {
  events::Box b;
  b.t_us = t_us;
  b.x = x;
  b.y = y;
  b.w = w;
  b.h = h;
  return b;
}

TEST(DemoTruth, GivenTicksEvery10ms_WhenAskedBetweenTicks_ThenTheNearestTickAndTiesGoEarlier) {
  TruthTrack truth(100.0);
  const std::vector<events::Box> boxes = {box_at(10'000, 1, 1), box_at(20'000, 2, 2), box_at(20'000, 3, 3)};
  truth.on_chunk(boxes, 30'000'000);
  ASSERT_TRUE(truth.at(14'999'999).has_value());
  EXPECT_EQ(truth.at(14'999'999)->size(), 1u);  // tick 10 ms
  EXPECT_EQ(truth.at(15'000'000)->size(), 1u);  // the tie: the earlier tick
  EXPECT_EQ(truth.at(15'000'001)->size(), 2u);  // tick 20 ms
  EXPECT_EQ(truth.at(2'000'000)->size(), 0u);   // tick 0: no gate in view, but known
  EXPECT_TRUE(truth.at(30'000'000).has_value());
  EXPECT_FALSE(truth.at(36'000'000).has_value());  // tick 40 ms is not simulated yet
}

TEST(DemoTruth, GivenForgottenTicks_WhenAskedBefore_ThenUnknown) {
  TruthTrack truth(100.0);
  const std::vector<events::Box> boxes = {box_at(10'000, 1, 1), box_at(50'000, 2, 2)};
  truth.on_chunk(boxes, 60'000'000);
  truth.forget_before(40'000'000);
  EXPECT_FALSE(truth.at(10'000'000).has_value());
  EXPECT_EQ(truth.at(50'000'000)->size(), 1u);
  EXPECT_THROW(TruthTrack(0.0), std::invalid_argument);
}

TEST(DemoTruth, GivenDetectionsAndTruth_WhenMatched_ThenGreedyByScoreAtIou05) {
  const std::vector<events::Box> truth = {box_at(0, 10, 10), box_at(0, 100, 100)};
  std::vector<detector::SensorDetection> det(3);
  det[0] = {12, 12, 40, 40, 0.6f, 0};    // IoU 0.82 with truth 0
  det[1] = {10, 10, 40, 40, 0.9f, 0};    // IoU 1 with truth 0, higher score: matched first
  det[2] = {160, 10, 40, 40, 0.8f, 0};   // nothing
  const WindowAgreement a = match_window(det, truth);
  EXPECT_EQ(a.true_positives, 1u);
  EXPECT_EQ(a.false_positives, 2u);  // det[0] finds truth 0 taken, det[2] overlaps nothing
  EXPECT_EQ(a.missed, 1u);           // truth 1
  const WindowAgreement none = match_window({}, truth);
  EXPECT_EQ(none.missed, 2u);
  const std::vector<detector::SensorDetection> shifted = {{30, 10, 40, 40, 0.9f, 0}};  // IoU 1/3
  EXPECT_EQ(match_window(shifted, truth).true_positives, 0u);
}

}  // namespace
}  // namespace evrace::tools::demo
