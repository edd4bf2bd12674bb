#include "demo_truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

#include "evrace/train/average_precision.hpp"

namespace evrace::tools::demo {

TruthTrack::TruthTrack(double label_rate_hz) {
  if (!(label_rate_hz > 0)) {
    throw std::invalid_argument(fmt::format("demo truth: label_rate_hz = {} must be > 0", label_rate_hz));
  }
  // The simulator's own rounding of the label period (simulator.cpp).
  period_ns_ = static_cast<int64_t>(std::llround(1e9 / label_rate_hz));
}

void TruthTrack::on_chunk(std::span<const events::Box> boxes, int64_t t_end_ns) {
  std::lock_guard lock(mutex_);
  for (const events::Box& b : boxes) {
    const int64_t tick = nearest_tick(static_cast<int64_t>(b.t_us) * 1000);
    by_tick_[tick].push_back(b);
  }
  simulated_until_ns_ = std::max(simulated_until_ns_, t_end_ns);
}

int64_t TruthTrack::nearest_tick(int64_t t_ns) const {
  if (t_ns <= 0) return 0;
  // Round half down: a time exactly between two ticks belongs to the earlier one.
  return (t_ns + (period_ns_ - 1) / 2) / period_ns_;
}

std::optional<std::vector<events::Box>> TruthTrack::at(int64_t t_ns) const {
  std::lock_guard lock(mutex_);
  const int64_t tick = nearest_tick(t_ns);
  if (tick * period_ns_ > simulated_until_ns_ || tick < forgotten_before_tick_) return std::nullopt;
  const auto it = by_tick_.find(tick);
  if (it == by_tick_.end()) return std::vector<events::Box>{};
  return it->second;
}

void TruthTrack::forget_before(int64_t t_ns) {
  std::lock_guard lock(mutex_);
  const int64_t tick = t_ns <= 0 ? 0 : t_ns / period_ns_;
  if (tick <= forgotten_before_tick_) return;
  forgotten_before_tick_ = tick;
  by_tick_.erase(by_tick_.begin(), by_tick_.lower_bound(tick));
}

WindowAgreement match_window(std::span<const detector::SensorDetection> detections,
                             std::span<const events::Box> truth, double iou_threshold) {
  std::vector<nn::Box> det_boxes, truth_boxes;
  std::vector<double> scores;
  for (const detector::SensorDetection& d : detections) {
    det_boxes.push_back({d.y, d.x, d.h, d.w});
    scores.push_back(d.score);
  }
  for (const events::Box& b : truth) truth_boxes.push_back({b.y, b.x, b.h, b.w});
  WindowAgreement out;
  for (const train::ScoredDetection& s :
       train::match_detections(det_boxes, scores, truth_boxes, iou_threshold)) {
    if (s.true_positive) {
      ++out.true_positives;
    } else {
      ++out.false_positives;
    }
  }
  out.missed = truth_boxes.size() - out.true_positives;
  return out;
}

}  // namespace evrace::tools::demo
