#include "evrace/train/average_precision.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace evrace::train {

std::vector<ScoredDetection> match_detections(const std::vector<nn::Box>& detections,
                                              const std::vector<double>& rank_scores,
                                              const std::vector<nn::Box>& truth, double iou_threshold) {
  if (detections.size() != rank_scores.size()) {
    throw std::invalid_argument("match_detections: " + std::to_string(detections.size()) + " detections but " +
                                std::to_string(rank_scores.size()) + " scores");
  }
  std::vector<size_t> order(detections.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rank_scores[a] > rank_scores[b]; });
  std::vector<bool> used(truth.size(), false);
  std::vector<ScoredDetection> out(detections.size());
  for (const size_t d : order) {
    double best = -1.0;
    size_t best_t = 0;
    for (size_t t = 0; t < truth.size(); ++t) {
      const double o = nn::iou(detections[d], truth[t]);
      if (o > best) {
        best = o;
        best_t = t;
      }
    }
    out[d].rank_score = rank_scores[d];
    if (best >= iou_threshold && !used[best_t]) {
      used[best_t] = true;
      out[d].true_positive = true;
    }
  }
  return out;
}

double voc_all_points_ap(const std::vector<double>& recall, const std::vector<double>& precision) {
  if (recall.size() != precision.size()) throw std::invalid_argument("voc_all_points_ap: length mismatch");
  std::vector<double> mrec{0.0}, mpre{0.0};
  mrec.insert(mrec.end(), recall.begin(), recall.end());
  mpre.insert(mpre.end(), precision.begin(), precision.end());
  mrec.push_back(1.0);
  mpre.push_back(0.0);
  for (size_t i = mpre.size() - 1; i > 0; --i) mpre[i - 1] = std::max(mpre[i - 1], mpre[i]);
  double ap = 0.0;
  for (size_t i = 1; i < mrec.size(); ++i) {
    if (mrec[i] != mrec[i - 1]) ap += (mrec[i] - mrec[i - 1]) * mpre[i];
  }
  return ap;
}

ApResult average_precision(std::vector<ScoredDetection> detections, int64_t truth_boxes) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const ScoredDetection& a, const ScoredDetection& b) { return a.rank_score > b.rank_score; });
  ApResult r;
  r.truth_boxes = truth_boxes;
  std::vector<double> recall, precision;
  for (const ScoredDetection& d : detections) {
    (d.true_positive ? r.true_positives : r.false_positives) += 1;
    const double tp = static_cast<double>(r.true_positives);
    const double rec = truth_boxes > 0 ? tp / static_cast<double>(truth_boxes) : 0.0;
    const double prec = tp / static_cast<double>(r.true_positives + r.false_positives);
    recall.push_back(rec);
    precision.push_back(prec);
    r.curve.push_back({rec, prec});
  }
  r.ap = truth_boxes > 0 ? voc_all_points_ap(recall, precision) : std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace evrace::train
