#pragma once
// The simulator's truth for `evrace demo`: gate boxes per label tick, recorded from
// sim::SimSource's chunk observer (on the driver's thread) and read by the viewer, and the
// agreement of one detection message with them.
//
// Rule (documented in the demo's header and summary): a detection message stands for the window
// ending at its header.stamp; its sensor time is the stamp minus the stream's host offset. The
// viewer finds the window's first event (window_events before it in the stream it received), and
// the truth is the label tick nearest the window's middle (ticks every 1 / label_rate_hz, 10 ms
// by default; a tie goes to the earlier tick; SPEC.md section 5). Detections and truth boxes are matched greedily in decreasing
// score at IoU >= 0.5 (PASCAL VOC, train::match_detections): matched = TP, unmatched detections =
// FP, unmatched truth boxes = missed.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "evrace/detector/window_inference.hpp"
#include "evrace/events/boxes.hpp"

namespace evrace::tools::demo {

class TruthTrack {
 public:
  // label_rate_hz > 0 (the simulator's sampling.label_rate_hz).
  explicit TruthTrack(double label_rate_hz);

  // From the chunk observer: the chunk's boxes and its end time (every tick <= t_end_ns done).
  void on_chunk(std::span<const events::Box> boxes, int64_t t_end_ns);
  // Boxes of the tick nearest t_ns (empty: no gate in view); nullopt when that tick is not
  // simulated yet or was forgotten.
  std::optional<std::vector<events::Box>> at(int64_t t_ns) const;
  // Frees the ticks before t_ns (the viewer asks in increasing time).
  void forget_before(int64_t t_ns);
  int64_t period_ns() const { return period_ns_; }

 private:
  int64_t nearest_tick(int64_t t_ns) const;

  mutable std::mutex mutex_;
  int64_t period_ns_;
  int64_t simulated_until_ns_ = -1;
  int64_t forgotten_before_tick_ = 0;
  std::map<int64_t, std::vector<events::Box>> by_tick_;  // tick index -> boxes (ticks with boxes only)
};

struct WindowAgreement {
  uint64_t true_positives = 0;
  uint64_t false_positives = 0;
  uint64_t missed = 0;
};

// detections in any order (ranked by score here), truth boxes of the same window.
WindowAgreement match_window(std::span<const detector::SensorDetection> detections,
                             std::span<const events::Box> truth, double iou_threshold = 0.5);

}  // namespace evrace::tools::demo
