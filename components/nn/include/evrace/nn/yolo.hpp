#pragma once
// YOLO output of the detectors (SPEC.md section 4): decoding with confidence threshold, crop and
// NMS, and the YOLOv1 loss with its gradient.
//
// Output layout: [batch x grid_rows*grid_cols*11], cell-major: value k of cell (r, c) at index
// (r*grid_cols + c)*11 + k (the reference's view(-1, 5, 7, 11) of the FC output). Channels per
// cell: 0-1 row offset of box 0/1's centre in the cell / cell height; 2-3 column offset / cell
// width; 4-5 sqrt(h / plane_rows); 6-7 sqrt(w / plane_cols); 8-9 confidence logits; 10 class logit.
//
// Cell size: plane_rows / grid_rows by plane_cols / grid_cols EXACT (191/5 = 38.2 by 255/7 =
// 36.43 px), not the reference's truncated 38 x 36, in decoding and in the loss alike.
// All boxes here are in NETWORK-PLANE pixels (row down, col right); mapping them to sensor
// pixels is the caller's job (the input plane's mapping knows the padding or resize).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace evrace::nn {

struct YoloGeometry {
  int32_t plane_rows = 191;
  int32_t plane_cols = 255;
  int32_t grid_rows = 5;
  int32_t grid_cols = 7;
  static constexpr int32_t kBoxes = 2;
  static constexpr int32_t kCellChannels = 11;

  double cell_height() const { return static_cast<double>(plane_rows) / grid_rows; }
  double cell_width() const { return static_cast<double>(plane_cols) / grid_cols; }
  int32_t outputs() const { return grid_rows * grid_cols * kCellChannels; }
};

// An axis-aligned box: top-left corner (row, col) and size, in plane pixels.
struct Box {
  double row = 0.0;
  double col = 0.0;
  double height = 0.0;
  double width = 0.0;

  double area() const { return height * width; }
};

// Intersection over union; zero when the boxes do not overlap or the union is empty. Each axis's
// overlap is clamped at zero BEFORE multiplying (the reference multiplied first, so two negative
// extents gave a positive overlap).
double iou(const Box& a, const Box& b);

struct Detection {
  Box box;
  double score = 0.0;  // sigmoid(confidence logit)
  int32_t class_id = 0;
  double class_logit = 0.0;  // the cell's raw class logit (the reference ranked by it)
};

// The detector's thresholds, written here once. Confidence: the reference's 0.3 for evaluation
// and offline runs, 0.6 on the robot. NMS IoU: the reference used 0.1; 0.3 was chosen on the
// validation split (docs/MODEL.md, "NMS threshold": +0.020 AP over 0.1, within 0.003 of the best
// value 0.4 with a fifth fewer false positives). A model file records its own (model_contract.hpp).
inline constexpr double kDefaultConfidenceThreshold = 0.3;
inline constexpr double kDefaultLiveConfidenceThreshold = 0.6;
inline constexpr double kDefaultNmsIou = 0.3;

struct DecodeOptions {
  double confidence_threshold = kDefaultConfidenceThreshold;  // keep iff score > threshold
  double nms_iou_threshold = kDefaultNmsIou;  // a box is suppressed by a better one with IoU > this
};

// The predictor (r, c, j) of one sample's outputs as a plane box, uncropped.
Box decode_box(const float* sample, const YoloGeometry& g, int32_t r, int32_t c, int32_t j);

// Decodes one sample (a row of the output; must have g.outputs() values): threshold, crop to the
// plane (boxes with nothing left are dropped), then greedy NMS in decreasing score order (ties:
// lower predictor index first). Throws std::invalid_argument on a wrong output size.
std::vector<Detection> decode(const float* sample, int64_t size, const YoloGeometry& g,
                              const DecodeOptions& options = {});

// Non-maximum suppression alone (by score, stable), for tests and callers with their own boxes.
std::vector<Detection> non_maximum_suppression(std::vector<Detection> detections, double iou_threshold);

struct YoloLossWeights {
  double coord = 5.0;
  double noobj = 0.5;
  double classification = 1.0;
};

struct YoloLoss {
  double total = 0.0;
  double coord = 0.0;           // 5 * mean (offset error^2, row + col)
  double size = 0.0;            // 5 * mean (sqrt-size error^2, h + w)
  double confidence = 0.0;      // mean (sigmoid(conf) - IoU)^2 of the responsible predictors
  double noobj = 0.0;           // 0.5 * mean over all other predictors of sigmoid(conf)^2
  double classification = 0.0;  // mean -log sigmoid(class logit) (one class: binary CE, target 1)
  int32_t truth_boxes = 0;      // valid truth boxes (positive size, centre inside the plane)
  Eigen::MatrixXd gradient;     // d total / d outputs, [batch x outputs]
};

// The YOLOv1 loss of SPEC.md section 4 over a batch: outputs [batch x g.outputs()], truth[b] the
// boxes of sample b (invalid ones ignored). The cell holding a truth centre is responsible; of its
// two predictors the one with the higher IoU (ties: predictor 0) is, IoU not differentiated.
// Truth-box terms are means over the valid truth boxes of the batch and are 0 (not NaN) without
// any; the no-object term is a mean over the predictors that are responsible for no truth box.
// Throws std::invalid_argument if the shapes disagree.
YoloLoss yolo_loss(const Eigen::MatrixXd& outputs, const std::vector<std::vector<Box>>& truth,
                   const YoloGeometry& g, const YoloLossWeights& weights = {});

}  // namespace evrace::nn
