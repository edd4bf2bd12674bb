#include "evrace/race/gate_source.hpp"

#include <algorithm>

#include "evrace/detector/detection_pipeline.hpp"
#include "evrace/events/window_truth.hpp"

namespace evrace::race {

NetworkGates::NetworkGates(detector::DetectorModel& model, const detector::DetectorConfig& config)
    : inference_(model, config.mapping_mode(),
                 detector::decode_options(config, config.confidence_threshold)) {}

std::vector<planner::GateBox> NetworkGates::detect(const detector::WindowJob& window) {
  const detector::WindowResult r = inference_.run(window);
  std::vector<planner::GateBox> boxes;
  for (const detector::SensorDetection& d : r.detections) {
    boxes.push_back({d.x + d.w / 2.0, d.y + d.h / 2.0, d.w, d.h, d.score});
  }
  return boxes;
}

void OracleGates::add_truth(std::span<const events::Box> boxes) {
  if (boxes.empty()) return;
  truth_.insert(truth_.end(), boxes.begin(), boxes.end());
  const uint64_t newest = boxes.back().t_us;
  const auto old = std::find_if(truth_.begin(), truth_.end(),
                                [&](const events::Box& b) { return b.t_us + 1'000'000 >= newest; });
  truth_.erase(truth_.begin(), old);
}

std::vector<planner::GateBox> OracleGates::detect(const detector::WindowJob& window) {
  events::LabelRule rule;
  rule.period_us = events::label_period_us(truth_);
  const std::vector<events::Box> truth =
      events::window_truth(truth_, window.first_t_ns / 1000, window.last_t_ns / 1000, rule);
  std::vector<planner::GateBox> boxes;
  for (const events::Box& b : truth) {
    boxes.push_back({b.x + b.w / 2.0, b.y + b.h / 2.0, b.w, b.h, 1.0});
  }
  return boxes;
}

TimedDetector::TimedDetector(GateSource& source, const DetectorTiming& timing)
    : source_(source), latency_ns_(static_cast<int64_t>(timing.latency_s * 1e9)) {}

void TimedDetector::window_completed(detector::WindowJob job) {
  if (waiting_) ++skipped_;
  waiting_ = std::move(job);
}

std::vector<TimedDetector::Result> TimedDetector::advance(int64_t now_ns) {
  std::vector<Result> done;
  for (;;) {
    if (running_ && running_->delivered_ns <= now_ns) {
      // Run at delivery: the oracle then has the camera's label ticks past the window's middle
      // (a network's result does not depend on when it is computed, only on the window order).
      running_->boxes = source_.detect(*running_job_);
      running_job_.reset();
      done.push_back(std::move(*running_));
      running_.reset();
    }
    if (running_ || !waiting_) break;
    // Free: start the waiting window when it completed (now or earlier, not before the last run).
    const int64_t start = std::max(waiting_->last_t_ns, busy_until_ns_);
    if (start > now_ns) break;
    Result r;
    r.window_last_ns = waiting_->last_t_ns;
    r.delivered_ns = start + latency_ns_;
    busy_until_ns_ = r.delivered_ns;
    running_ = std::move(r);
    running_job_ = std::move(waiting_);
    waiting_.reset();
    ++run_;
  }
  return done;
}

}  // namespace evrace::race
