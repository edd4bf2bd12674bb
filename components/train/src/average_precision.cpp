#include "evrace/train/average_precision.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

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
      out[d].matched_truth = static_cast<int32_t>(best_t);
    }
  }
  return out;
}

std::vector<SizeBin> size_bins() {
  const double edges[] = {0.0, 16.0, 32.0, 48.0, 64.0, 96.0, 128.0, std::numeric_limits<double>::infinity()};
  std::vector<SizeBin> bins;
  for (size_t i = 0; i + 1 < std::size(edges); ++i) bins.push_back({edges[i], edges[i + 1]});
  return bins;
}

namespace {
SizeBin& bin_of(std::vector<SizeBin>& bins, const nn::Box& b) {
  const double s = std::sqrt(std::max(0.0, b.area()));
  for (SizeBin& bin : bins) {
    if (s < bin.max_px) return bin;
  }
  return bins.back();
}
}  // namespace

void tally_sizes(std::vector<SizeBin>& bins, const std::vector<nn::Box>& detections,
                 const std::vector<ScoredDetection>& matched, const std::vector<nn::Box>& truth) {
  if (bins.empty() || detections.size() != matched.size()) {
    throw std::invalid_argument("tally_sizes: no bins, or " + std::to_string(matched.size()) + " matches for " +
                                std::to_string(detections.size()) + " detections");
  }
  std::vector<bool> found(truth.size(), false);
  for (size_t d = 0; d < detections.size(); ++d) {
    SizeBin& bin = bin_of(bins, detections[d]);
    ++bin.detections;
    if (matched[d].true_positive) {
      ++bin.true_positives;
      const auto t = static_cast<size_t>(matched[d].matched_truth);
      if (t >= truth.size()) throw std::invalid_argument("tally_sizes: a match names no truth box of the window");
      found[t] = true;
    }
  }
  for (size_t t = 0; t < truth.size(); ++t) {
    SizeBin& bin = bin_of(bins, truth[t]);
    ++bin.truth_boxes;
    if (found[t]) ++bin.truth_matched;
  }
}

void add_sizes(std::vector<SizeBin>& a, const std::vector<SizeBin>& b) {
  if (a.empty()) a = size_bins();
  if (b.empty()) return;
  if (a.size() != b.size()) throw std::invalid_argument("add_sizes: different bins");
  for (size_t i = 0; i < a.size(); ++i) {
    a[i].truth_boxes += b[i].truth_boxes;
    a[i].truth_matched += b[i].truth_matched;
    a[i].detections += b[i].detections;
    a[i].true_positives += b[i].true_positives;
  }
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
