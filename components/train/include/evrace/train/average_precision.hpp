#pragma once
// PASCAL VOC detection scoring (SPEC.md section 7): greedy matching per window at IoU >= 0.5,
// average precision as the all-points interpolated area under the precision/recall curve.

#include <cstdint>
#include <vector>

#include "evrace/nn/yolo.hpp"

namespace evrace::train {

// One ranked detection after matching.
struct ScoredDetection {
  double rank_score = 0.0;  // what the detections are sorted by (confidence, or the class logit)
  bool true_positive = false;
  int32_t matched_truth = -1;  // a true positive: the index of its truth box in the window's list
};

// Matches one window's detections against its truth boxes: in decreasing rank order (ties: input
// order), a detection is a true positive if its best IoU over the truth boxes is >= iou_threshold
// and that truth box is not matched yet (VOC: the best-overlapping truth box only), else a false
// positive. Returns one entry per detection, in input order.
std::vector<ScoredDetection> match_detections(const std::vector<nn::Box>& detections,
                                              const std::vector<double>& rank_scores,
                                              const std::vector<nn::Box>& truth, double iou_threshold = 0.5);

struct PrPoint {
  double recall = 0.0;
  double precision = 0.0;
};

struct ApResult {
  double ap = 0.0;          // NaN when there is no truth box
  int64_t true_positives = 0;
  int64_t false_positives = 0;
  int64_t truth_boxes = 0;
  std::vector<PrPoint> curve;  // one point per ranked detection
};

// All-points VOC AP of pooled detections (sorted here by rank_score, decreasing, stable):
// recall = cumTP / truth_boxes, precision = cumTP / (cumTP + cumFP); precision made monotone from
// the right; AP = sum over recall steps of (r_i - r_{i-1}) * p_i.
ApResult average_precision(std::vector<ScoredDetection> detections, int64_t truth_boxes);

// The area alone from a curve (recall non-decreasing), for tests against published examples.
double voc_all_points_ap(const std::vector<double>& recall, const std::vector<double>& precision);

// Where the misses and the false positives are, by box size (sqrt of the area, in the boxes'
// pixels), at the detection threshold: per size bin, the truth boxes and how many of them a
// detection matched (recall), and the detections and how many of them are true positives
// (precision). A truth box counts in its own bin, a detection in its own (a true positive may sit
// in a neighbouring bin to its truth box's).
struct SizeBin {
  double min_px = 0.0;  // sqrt(area) in [min_px, max_px)
  double max_px = 0.0;  // infinity for the last bin
  int64_t truth_boxes = 0;
  int64_t truth_matched = 0;
  int64_t detections = 0;
  int64_t true_positives = 0;
};
// Bins with edges 16, 32, 48, 64, 96 and 128 px (7 bins, from 0 to infinity).
std::vector<SizeBin> size_bins();
// Adds one window's detections (matched by match_detections) and truth boxes to `bins`.
void tally_sizes(std::vector<SizeBin>& bins, const std::vector<nn::Box>& detections,
                 const std::vector<ScoredDetection>& matched, const std::vector<nn::Box>& truth);
// Adds b's counts to a's (the same bins).
void add_sizes(std::vector<SizeBin>& a, const std::vector<SizeBin>& b);

}  // namespace evrace::train
