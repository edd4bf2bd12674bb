#pragma once
// The race planner without DDS: per event window, which detected box is the next gate.
// The paper's rule (SPEC.md section 9): the largest box is the next gate. What a race adds:
//   - association: once a gate is chosen, the box that overlaps it (IoU >= association_iou) or
//     whose centre moved less than association_px, and whose area changed by at most a factor
//     association_area_ratio, stays the target, even when another box is larger (the next gate,
//     far behind a close one, is small: the ratio keeps it apart); a jump to another gate happens
//     only once the target is gone;
//   - confirmation: a new target (the largest box) is taken only once boxes associated with it
//     came in confirm_windows consecutive windows, so that a false detection that flickers for
//     a window or two does not send the drone elsewhere;
//   - hold: a target that was close (box area >= close_area_fraction of the image) and leaves
//     the view is held (its last box, unchanged) for hold_s: the drone loses sight of the gate in
//     the last second before passing it (the paper); a far target that vanishes is held for
//     lost_s, then dropped (Searching);
//   - passage: a held close target whose hold ran out is passed: the gate index advances, a lap
//     ends after gate_count gates, the race after laps laps;
//   - bad boxes (non-finite, sizes <= 0 or larger than twice the image, centres outside the
//     image, scores outside [0, 1]) are rejected and counted, never chosen.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace evrace::planner {

struct PlannerParams {
  double min_score = 0.0;             // boxes scoring below are ignored (0..1)
  double association_iou = 0.05;      // same gate as the target at this IoU or more (0..1)
  double association_px = 40.0;       // [px] or a centre this close to the target's
  double association_area_ratio = 3.0;  // and an area within this factor of the target's (>= 1)
  double close_area_fraction = 0.15;  // target area / image area above which it is close (0..1)
  uint32_t confirm_windows = 3;       // consecutive windows that confirm a new target (>= 1)
  double hold_s = 1.0;                // [s] hold of a close target out of view, then passed
  double lost_s = 0.5;                // [s] hold of a far target out of view, then dropped
  uint32_t gate_count = 4;            // gates in a lap (>= 1)
  uint32_t laps = 1;                  // laps in the race (>= 1)
  uint32_t image_width = 240;         // [px]
  uint32_t image_height = 180;        // [px]
};

// Throws std::invalid_argument naming the field and value.
void validate(const PlannerParams& params);

// A detected gate in sensor pixels: centre (x right, y down) and size.
struct GateBox {
  double cx = 0, cy = 0, w = 0, h = 0;
  double score = 0;
};

enum class TargetState : uint8_t { Searching = 0, Tracking = 1, Holding = 2, Passed = 3 };
std::string_view state_name(TargetState state);  // "searching", "tracking", "holding", "passed"

struct TargetDecision {
  int64_t t_ns = 0;
  TargetState state = TargetState::Searching;
  std::optional<GateBox> target;  // Tracking: this window's box; Holding: the last box seen
  double age_s = 0;               // since the target was last seen (0 when Tracking)
  uint32_t detection_count = 0;   // valid boxes in this window
  uint32_t gate_index = 0;        // next gate of the lap, 0-based
  uint32_t lap = 0;               // current lap, 0-based
  uint32_t gates_passed = 0;      // over the race
  bool finished = false;          // every lap flown
};

struct PlannerCounters {
  uint64_t windows = 0;
  uint64_t rejected_boxes = 0;
  uint64_t rejected_windows = 0;  // a time before the previous window's
  uint64_t acquisitions = 0;      // a new target chosen (largest box)
  uint64_t passages = 0;
  uint64_t drops = 0;             // far targets lost
};

class RacePlanner {
 public:
  explicit RacePlanner(const PlannerParams& params);  // validate()s

  // One window's detections at t_ns (the window's last event). A t_ns before the previous
  // window's is rejected (counted) and answered with the previous decision.
  TargetDecision on_window(int64_t t_ns, std::span<const GateBox> boxes);

  const TargetDecision& last() const { return last_; }
  const PlannerCounters& counters() const { return counters_; }
  const PlannerParams& params() const { return params_; }

 private:
  bool valid(const GateBox& box) const;
  bool close(const GateBox& box) const;
  std::optional<GateBox> associated(std::span<const GateBox> boxes, const GateBox& to) const;
  void acquire(std::span<const GateBox> boxes, int64_t t_ns);
  void pass_gate();

  PlannerParams params_;
  std::optional<GateBox> target_;
  std::optional<GateBox> candidate_;  // a new target being confirmed
  uint32_t candidate_hits_ = 0;
  int64_t last_seen_ns_ = 0;
  bool target_close_ = false;
  bool have_time_ = false;
  int64_t last_t_ns_ = 0;
  TargetDecision last_;
  PlannerCounters counters_;
};

double iou(const GateBox& a, const GateBox& b);

}  // namespace evrace::planner
