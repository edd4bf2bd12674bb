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
// With a gate map and the drone's pose (set_map, on_pose; beyond the paper, gate_map.hpp):
//   - a new target is taken only among boxes whose bearing agrees with the map's bearing of the
//     next gate (within map_bearing_tol_deg plus the angle map_radius_m subtends at the gate's
//     distance) and whose height fits the map's distance (map_size_ratio), so that a gate just
//     passed, seen again from behind, or a later gate in view is not flown to; a tracked target
//     is still followed by the image alone;
//   - the gate is passed when the pose crosses its mapped plane, moved map_passage_after_m
//     along the normal (clear of the frame), inside the opening widened by map_passage_margin_m:
//     at once, not a hold later; the hold stays as the fallback, but only within
//     map_hold_pass_radius_m of the mapped gate (a close false box that vanishes far from any
//     gate, e.g. on the floor before take-off, is dropped, not passed), and a close gate still
//     before its plane within that radius stays held past hold_s (a slow approach);
//   - when the next gate lies back through the plane of the gate just passed and the straight
//     way to it would meet that gate's frame (a turn of more than 90 deg), the planner first
//     steers around the frame (a waypoint map_detour_clearance_m beyond it), with no target;
//   - every decision carries the map's bearing of the next gate (or of that waypoint), which
//     the controller turns toward while searching.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "evrace/planner/gate_map.hpp"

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
  // Used only with a gate map:
  double camera_hfov_deg = 60.0;      // [deg] horizontal field of view (forward-looking camera)
  double camera_vfov_deg = 50.0;      // [deg] vertical field of view
  double gate_frame_m = 0.2;          // [m] width of a gate's frame bars (its box is the frame's)
  double map_size_ratio = 1.6;        // box height within this factor of the map's prediction
  double map_bearing_tol_deg = 5.0;   // [deg] a box this far from the map's bearing may be the gate
  double map_radius_m = 0.5;          // [m] plus the angle this subtends at the gate's distance
  double map_passage_margin_m = 0.75;  // [m] crossing the mapped plane this far outside the opening
  double map_passage_after_m = 0.5;   // [m] passed once this far through (clear of the frame)
  double map_detour_clearance_m = 0.6;  // [m] between the drone's path and a passed gate's frame
  double map_hold_pass_radius_m = 2.0;  // [m] a hold that runs out farther from the gate: no passage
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
  std::optional<double> next_gate_bearing;  // [rad] the map's, right positive (with a map and a pose)
  std::optional<double> next_gate_distance;  // [m] the map's, horizontal, to the next gate itself
};

struct PlannerCounters {
  uint64_t windows = 0;
  uint64_t rejected_boxes = 0;
  uint64_t rejected_windows = 0;  // a time before the previous window's
  uint64_t acquisitions = 0;      // a new target chosen (largest box)
  uint64_t passages = 0;
  uint64_t drops = 0;             // far targets lost
  uint64_t map_rejected_boxes = 0;  // boxes not where the map puts the next gate (acquisition)
  uint64_t map_passages = 0;        // passages by crossing the mapped gate
  uint64_t detour_windows = 0;      // windows spent steering around a passed gate's frame
  uint64_t map_refused_passages = 0;  // holds that ran out far from the mapped gate (dropped)
};

class RacePlanner {
 public:
  explicit RacePlanner(const PlannerParams& params);  // validate()s

  // One window's detections at t_ns (the window's last event). A t_ns before the previous
  // window's is rejected (counted) and answered with the previous decision.
  TargetDecision on_window(int64_t t_ns, std::span<const GateBox> boxes);

  // The gate map of the track (gate_count must equal its size); throws std::invalid_argument.
  void set_map(GateMap map);
  // The drone's latest pose (PX4's odometry), in the map's frame. Without a map: ignored.
  void on_pose(const MapPose& pose);
  bool has_map() const { return !map_.gates.empty(); }

  const TargetDecision& last() const { return last_; }
  const PlannerCounters& counters() const { return counters_; }
  const PlannerParams& params() const { return params_; }

 private:
  bool valid(const GateBox& box) const;
  bool close(const GateBox& box) const;
  std::optional<GateBox> associated(std::span<const GateBox> boxes, const GateBox& to) const;
  void acquire(std::span<const GateBox> boxes, int64_t t_ns);
  void pass_gate();
  bool where_map_expects(const GateBox& box) const;
  std::optional<MappedGate> detour() const;
  bool near_mapped_gate() const;   // true without a map
  bool mapped_gate_ahead() const;  // near and before its plane; false without a map  // the waypoint around the passed gate, when in the way
  const TargetDecision& with_bearing();  // last_, with the map's bearing of the next gate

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
  GateMap map_;
  std::optional<MapPose> pose_;
  bool map_passed_ = false;  // the pose crossed the next gate since the last window
};

double iou(const GateBox& a, const GateBox& b);

}  // namespace evrace::planner
