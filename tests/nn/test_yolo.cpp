// YOLO: IoU with the clamping fix, decoding (exact cell size, threshold, crop, NMS), the loss on
// hand-computed cases (including a batch without truth boxes) and its gradient by finite
// differences.

#include <gtest/gtest.h>

#include <cmath>

#include "evrace/nn/yolo.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

TEST(Yolo, GivenOverlappingAndDisjointBoxes_WhenIoU_ThenExactRatioAndZeroForNegativeExtents) {
  EXPECT_DOUBLE_EQ(iou({0, 0, 2, 2}, {1, 1, 2, 2}), 1.0 / 7.0);
  // Both extents negative: the reference's product gave a positive "overlap" of 16.
  EXPECT_EQ(iou({0, 0, 1, 1}, {5, 5, 1, 1}), 0.0);
  EXPECT_EQ(iou({0, 0, 1, 1}, {0, 5, 1, 1}), 0.0);
  EXPECT_EQ(iou({0, 0, 0, 0}, {0, 0, 0, 0}), 0.0);
}

std::vector<float> quiet_output(const YoloGeometry& g) {
  std::vector<float> out(static_cast<size_t>(g.outputs()), 0.0F);
  for (int32_t cell = 0; cell < g.grid_rows * g.grid_cols; ++cell) {
    out[static_cast<size_t>(cell * 11 + 8)] = -5.0F;
    out[static_cast<size_t>(cell * 11 + 9)] = -5.0F;
  }
  return out;
}

TEST(Yolo, GivenOneConfidentPredictor_WhenDecoded_ThenBoxUsesExactCellSize) {
  const YoloGeometry g;
  EXPECT_DOUBLE_EQ(g.cell_height(), 38.2);
  EXPECT_DOUBLE_EQ(g.cell_width(), 255.0 / 7.0);
  std::vector<float> out = quiet_output(g);
  const size_t base = (2 * 7 + 3) * 11;  // cell (2, 3), box 1
  out[base + 1] = 0.5F;
  out[base + 3] = 0.25F;
  out[base + 5] = std::sqrt(0.2F);
  out[base + 7] = std::sqrt(0.1F);
  out[base + 9] = 2.0F;
  const auto d = decode(out.data(), static_cast<int64_t>(out.size()), g);
  ASSERT_EQ(d.size(), 1U);
  EXPECT_NEAR(d[0].score, sigmoid(2.0), 1e-7);
  EXPECT_NEAR(d[0].box.height, 0.2 * 191, 1e-4);
  EXPECT_NEAR(d[0].box.width, 0.1 * 255, 1e-4);
  EXPECT_NEAR(d[0].box.row, 2.5 * 38.2 - 0.1 * 191, 1e-4);
  EXPECT_NEAR(d[0].box.col, 3.25 * 255.0 / 7.0 - 0.05 * 255, 1e-4);
}

TEST(Yolo, GivenBoxOverThePlaneCorner_WhenDecoded_ThenCroppedToThePlane) {
  const YoloGeometry g;
  std::vector<float> out = quiet_output(g);
  out[0] = 0.0F;  // cell (0, 0), box 0, centre at the plane corner
  out[2] = 0.0F;
  out[4] = std::sqrt(0.2F);
  out[6] = std::sqrt(0.2F);
  out[8] = 3.0F;
  const auto d = decode(out.data(), static_cast<int64_t>(out.size()), g);
  ASSERT_EQ(d.size(), 1U);
  EXPECT_EQ(d[0].box.row, 0.0);
  EXPECT_EQ(d[0].box.col, 0.0);
  EXPECT_NEAR(d[0].box.height, 0.1 * 191, 1e-4);
  EXPECT_NEAR(d[0].box.width, 0.1 * 255, 1e-4);
}

TEST(Yolo, GivenThresholds_WhenDecoded_ThenStrictConfidenceAndNmsByScore) {
  const YoloGeometry g;
  std::vector<float> out = quiet_output(g);
  // Two boxes in neighbouring cells with a large overlap, one weaker box far away.
  for (const auto& [cell, logit] : std::vector<std::pair<int, float>>{{8, 1.0F}, {9, 2.0F}, {30, 0.5F}}) {
    const size_t base = static_cast<size_t>(cell) * 11;
    out[base + 0] = 0.5F;
    out[base + 2] = 0.5F;
    out[base + 4] = std::sqrt(0.3F);
    out[base + 6] = std::sqrt(0.3F);
    out[base + 8] = logit;
  }
  auto d = decode(out.data(), static_cast<int64_t>(out.size()), g);
  ASSERT_EQ(d.size(), 2U);
  EXPECT_NEAR(d[0].score, sigmoid(2.0), 1e-7);  // cell 9 beats cell 8
  EXPECT_NEAR(d[1].score, sigmoid(0.5), 1e-7);
  DecodeOptions strict;
  strict.confidence_threshold = sigmoid(1.0);  // keep iff score > threshold: cell 8 is out anyway
  strict.nms_iou_threshold = 0.99;             // nothing suppressed
  d = decode(out.data(), static_cast<int64_t>(out.size()), g, strict);
  ASSERT_EQ(d.size(), 1U);
  strict.confidence_threshold = 0.3;
  d = decode(out.data(), static_cast<int64_t>(out.size()), g, strict);
  EXPECT_EQ(d.size(), 3U);
  EXPECT_THROW(decode(out.data(), 384, g), std::invalid_argument);
}

TEST(Yolo, GivenHandComputedCase_WhenLoss_ThenEveryTermAsWorkedOut) {
  YoloGeometry g;
  g.plane_rows = 10;
  g.plane_cols = 10;
  g.grid_rows = 1;
  g.grid_cols = 1;
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(1, 11);
  out(0, 0) = 0.7;  // box 0 centre row 7 (truth: 5)
  out(0, 2) = 0.5;
  out(0, 4) = std::sqrt(0.4);
  out(0, 6) = std::sqrt(0.9);
  out(0, 1) = 0.0;  // box 1: 0.1 x 0.1 at the corner, IoU 0
  out(0, 3) = 0.0;
  out(0, 5) = 0.1;
  out(0, 7) = 0.1;
  // Confidence and class logits 0: sigmoid 0.5.
  const std::vector<std::vector<Box>> truth{{{3.0, 0.5, 4.0, 9.0}}};  // centre (5, 5), 4 x 9
  const YoloLoss l = yolo_loss(out, truth, g);
  EXPECT_EQ(l.truth_boxes, 1);
  EXPECT_NEAR(l.coord, 5.0 * 0.2 * 0.2, 1e-12);
  EXPECT_NEAR(l.size, 0.0, 1e-12);
  // Rows 5-9 against 3-7 over the same columns: IoU 2/6 = 1/3.
  EXPECT_NEAR(l.confidence, (0.5 - 1.0 / 3.0) * (0.5 - 1.0 / 3.0), 1e-12);
  EXPECT_NEAR(l.noobj, 0.5 * 0.25, 1e-12);
  EXPECT_NEAR(l.classification, std::log(2.0), 1e-12);
  EXPECT_NEAR(l.total, 0.2 + 1.0 / 36.0 + 0.125 + std::log(2.0), 1e-12);
  // Gradient of the coordinate term: 5 * 2 * 0.2.
  EXPECT_NEAR(l.gradient(0, 0), 2.0, 1e-12);
  EXPECT_EQ(l.gradient(0, 1), 0.0);
  EXPECT_NEAR(l.gradient(0, 10), 0.5 - 1.0, 1e-12);
}

TEST(Yolo, GivenBatchWithoutTruthBoxes_WhenLoss_ThenFiniteAndOnlyTheNoObjectTerm) {
  const YoloGeometry g;
  Random rng(401);
  const Eigen::MatrixXd out = testing::random_matrix(rng, 2, g.outputs()).cast<double>();
  const YoloLoss l = yolo_loss(out, {{}, {{0, 0, 0, 5}}}, g);  // the second box has no height: invalid
  EXPECT_EQ(l.truth_boxes, 0);
  ASSERT_TRUE(std::isfinite(l.total));
  double want = 0.0;
  for (int b = 0; b < 2; ++b)
    for (int cell = 0; cell < 35; ++cell)
      for (int j = 0; j < 2; ++j) want += sigmoid(out(b, cell * 11 + 8 + j)) * sigmoid(out(b, cell * 11 + 8 + j));
  EXPECT_NEAR(l.total, 0.5 * want / 140.0, 1e-12);
  EXPECT_TRUE(l.gradient.allFinite());
}

TEST(Yolo, GivenRandomOutputsAndTruths_WhenLossGradient_ThenMatchesFiniteDifferences) {
  const YoloGeometry g;
  Random rng(402);
  Eigen::MatrixXd out = testing::random_matrix(rng, 2, g.outputs()).cast<double>();
  out = out.array() * 0.5 + 0.5;  // offsets and sqrt sizes in a plausible range
  const std::vector<std::vector<Box>> truth{{{20, 30, 40, 50}, {120, 200, 30, 20}}, {{60, 10, 25, 80}}};
  const YoloLoss l = yolo_loss(out, truth, g);
  EXPECT_EQ(l.truth_boxes, 3);
  EXPECT_GT(l.confidence, 0.0);
  for (Eigen::Index b = 0; b < 2; ++b)
    for (Eigen::Index i = 0; i < out.cols(); ++i) {
      // The IoU target is not differentiated: for the box channels the confidence term, whose
      // only dependence on them is through the IoU, is held out of the difference.
      const bool box_channel = i % 11 < 8;
      const double numeric = testing::central_difference(out(b, i), [&] {
        const YoloLoss v = yolo_loss(out, truth, g);
        return box_channel ? v.total - v.confidence : v.total;
      });
      testing::expect_gradient(l.gradient(b, i), numeric, 1e-6, "output " + std::to_string(b) + "," + std::to_string(i));
    }
}

TEST(Yolo, GivenMismatchedShapes_WhenLoss_ThenClearError) {
  const YoloGeometry g;
  EXPECT_THROW(yolo_loss(Eigen::MatrixXd::Zero(1, 384), {{}}, g), std::invalid_argument);
  EXPECT_THROW(yolo_loss(Eigen::MatrixXd::Zero(2, 385), {{}}, g), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::nn
