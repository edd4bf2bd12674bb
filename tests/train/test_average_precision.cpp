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

TEST(MatchDetections, GivenTruePositives_WhenMatched_ThenEachNamesItsTruthBox) {
  const std::vector<nn::Box> truth{{0, 0, 10, 10}, {50, 50, 30, 30}};
  const auto m = match_detections({{50, 51, 30, 30}, {100, 100, 5, 5}, {0, 1, 10, 10}}, {0.9, 0.8, 0.7}, truth);
  EXPECT_EQ(m[0].matched_truth, 1);
  EXPECT_EQ(m[1].matched_truth, -1);
  EXPECT_EQ(m[2].matched_truth, 0);
}

// Truth boxes of 10, 40 and 100 px (sqrt of the area) and 60 x 60; detections: one on the 40 px
// truth, a 20 px false positive, one of 110 x 100 px on the 100 px truth (104.9 px, same bin), and
// a 70 x 70 detection of the 60 px truth (IoU 0.73): a true positive counted in the 64-96 bin
// while its truth is in the 48-64 bin.
TEST(SizeBins, GivenHandPlacedBoxes_WhenTallied_ThenEachBoxCountsInItsOwnBin) {
  std::vector<SizeBin> bins = size_bins();
  ASSERT_EQ(bins.size(), 7u);
  EXPECT_EQ(bins[0].max_px, 16.0);
  EXPECT_TRUE(std::isinf(bins[6].max_px));
  const std::vector<nn::Box> truth{{0, 0, 10, 10}, {20, 20, 40, 40}, {0, 100, 100, 100}, {150, 0, 60, 60}};
  const std::vector<nn::Box> dets{{20, 20, 40, 40}, {70, 0, 20, 20}, {0, 100, 110, 100}, {145, 0, 70, 70}};
  const auto m = match_detections(dets, {0.9, 0.8, 0.7, 0.6}, truth);
  tally_sizes(bins, dets, m, truth);
  auto expect = [&](size_t b, int64_t truth_boxes, int64_t matched, int64_t detections, int64_t tp) {
    EXPECT_EQ(bins[b].truth_boxes, truth_boxes) << b;
    EXPECT_EQ(bins[b].truth_matched, matched) << b;
    EXPECT_EQ(bins[b].detections, detections) << b;
    EXPECT_EQ(bins[b].true_positives, tp) << b;
  };
  expect(0, 1, 0, 0, 0);  // <16: the 10 px truth, missed
  expect(1, 0, 0, 1, 0);  // 16-32: the 20 px false positive
  expect(2, 1, 1, 1, 1);  // 32-48
  expect(3, 1, 1, 0, 0);  // 48-64: the 60 px truth, found by a 70 px detection
  expect(4, 0, 0, 1, 1);  // 64-96
  expect(5, 1, 1, 1, 1);  // 96-128
  expect(6, 0, 0, 0, 0);
  std::vector<SizeBin> sum;
  add_sizes(sum, bins);
  add_sizes(sum, bins);
  EXPECT_EQ(sum[5].truth_matched, 2);
  EXPECT_THROW(tally_sizes(bins, dets, {}, truth), std::invalid_argument);
}

TEST(MatchDetections, GivenMismatchedScores_WhenMatched_ThenThrows) {
  EXPECT_THROW(match_detections({{0, 0, 1, 1}}, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::train
