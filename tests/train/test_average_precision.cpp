// VOC matching and all-points AP (average_precision.hpp) on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "evrace/train/average_precision.hpp"

namespace evrace::train {
namespace {

std::vector<ScoredDetection> ranked(std::initializer_list<bool> tps) {
  std::vector<ScoredDetection> d;
  double score = 1.0;
  for (const bool tp : tps) {
    d.push_back({score, tp});
    score -= 0.1;
  }
  return d;
}

TEST(AveragePrecision, GivenTpFpTpFpWithThreeTruths_WhenScored_ThenAllPointsApIsFiveNinths) {
  // recall 1/3 1/3 2/3 2/3, precision 1 1/2 2/3 1/2: area = 1/3 * 1 + 1/3 * 2/3 = 5/9.
  const ApResult r = average_precision(ranked({true, false, true, false}), 3);
  EXPECT_NEAR(r.ap, 5.0 / 9.0, 1e-12);
  EXPECT_EQ(r.true_positives, 2);
  EXPECT_EQ(r.false_positives, 2);
  ASSERT_EQ(r.curve.size(), 4u);
  EXPECT_NEAR(r.curve[2].recall, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.curve[2].precision, 2.0 / 3.0, 1e-12);
}

TEST(AveragePrecision, GivenFalsePositiveRankedFirst_WhenScored_ThenApIsHalf) {
  EXPECT_NEAR(average_precision(ranked({false, true}), 1).ap, 0.5, 1e-12);
}

TEST(AveragePrecision, GivenEveryTruthFoundWithoutFalsePositives_WhenScored_ThenApIsOne) {
  EXPECT_NEAR(average_precision(ranked({true, true, true}), 3).ap, 1.0, 1e-12);
}

TEST(AveragePrecision, GivenUnsortedInput_WhenScored_ThenDetectionsAreRankedByScore) {
  // Ranked: TP then FP; two truths: recall 1/2 at precision 1 -> 0.5.
  std::vector<ScoredDetection> d{{0.2, false}, {0.9, true}};
  EXPECT_NEAR(average_precision(d, 2).ap, 0.5, 1e-12);
}

TEST(AveragePrecision, GivenMissedTruths_WhenScored_ThenRecallCapsTheArea) {
  // One TP of four truths, nothing else: 1/4 * 1.
  EXPECT_NEAR(average_precision(ranked({true}), 4).ap, 0.25, 1e-12);
  EXPECT_NEAR(average_precision({}, 2).ap, 0.0, 1e-12);
}

TEST(AveragePrecision, GivenNoTruthBoxes_WhenScored_ThenApIsNanAndFalsePositivesCounted) {
  const ApResult r = average_precision(ranked({false, false}), 0);
  EXPECT_TRUE(std::isnan(r.ap));
  EXPECT_EQ(r.false_positives, 2);
}

TEST(VocAllPoints, GivenThePrecisionDip_WhenIntegrated_ThenPrecisionIsMadeMonotoneFromTheRight) {
  // The later higher precision (0.8 at recall 0.6) lifts the dip at recall 0.4.
  EXPECT_NEAR(voc_all_points_ap({0.2, 0.4, 0.6}, {1.0, 0.5, 0.8}), 0.2 * 1.0 + 0.2 * 0.8 + 0.2 * 0.8, 1e-12);
}

TEST(MatchDetections, GivenTwoDetectionsOfOneTruth_WhenMatched_ThenTheHigherRankedOneIsTheTruePositive) {
  const std::vector<nn::Box> truth{{10, 10, 20, 20}};
  const std::vector<nn::Box> dets{{10, 10, 20, 20}, {11, 11, 20, 20}};
  const auto m = match_detections(dets, {0.4, 0.9}, truth);
  EXPECT_FALSE(m[0].true_positive);  // ranked second, truth already taken
  EXPECT_TRUE(m[1].true_positive);
}

TEST(MatchDetections, GivenOverlapJustBelowHalf_WhenMatched_ThenFalsePositive) {
  const std::vector<nn::Box> truth{{0, 0, 10, 10}};
  // Width 10 shifted by 4: intersection 60, union 140 -> 0.43.
  const auto below = match_detections({{0, 4, 10, 10}}, {0.9}, truth);
  EXPECT_FALSE(below[0].true_positive);
  // Shifted by 3: 70 / 130 = 0.54.
  const auto above = match_detections({{0, 3, 10, 10}}, {0.9}, truth);
  EXPECT_TRUE(above[0].true_positive);
}

TEST(MatchDetections, GivenMismatchedScores_WhenMatched_ThenThrows) {
  EXPECT_THROW(match_detections({{0, 0, 1, 1}}, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::train
