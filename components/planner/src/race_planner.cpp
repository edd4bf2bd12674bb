#include "evrace/planner/race_planner.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace evrace::planner {

namespace {

void check(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi)) {
    throw std::invalid_argument(
        fmt::format("planner {} = {} is out of range [{}, {}]", name, value, lo, hi));
  }
}

double area(const GateBox& b) { return b.w * b.h; }

constexpr double kMaxPoseStepM = 2.0;  // [m] between two poses, or no passage is read from them

}  // namespace

std::string_view state_name(TargetState state) {
  switch (state) {
    case TargetState::Searching: return "searching";
    case TargetState::Tracking: return "tracking";
    case TargetState::Holding: return "holding";
    case TargetState::Passed: return "passed";
  }
  return "?";
}

void validate(const PlannerParams& p) {
  check(p.min_score, 0, 1, "min_score");
  check(p.association_iou, 0, 1, "association_iou");
  check(p.association_px, 0, 1e4, "association_px");
  check(p.association_area_ratio, 1, 1e4, "association_area_ratio");
  check(p.close_area_fraction, 0, 1, "close_area_fraction");
  check(p.confirm_windows, 1, 1000, "confirm_windows");
  check(p.hold_s, 0, 60, "hold_s");
  check(p.lost_s, 0, 60, "lost_s");
  check(p.gate_count, 1, 1000, "gate_count");
  check(p.laps, 1, 1000, "laps");
  check(p.image_width, 1, 1e5, "image_width");
  check(p.image_height, 1, 1e5, "image_height");
  check(p.camera_hfov_deg, 1, 179, "camera_hfov_deg");
  check(p.map_bearing_tol_deg, 0, 180, "map_bearing_tol_deg");
  check(p.map_radius_m, 0, 100, "map_radius_m");
  check(p.map_passage_margin_m, 0, 100, "map_passage_margin_m");
  check(p.map_passage_after_m, 0, 100, "map_passage_after_m");
  check(p.camera_vfov_deg, 1, 179, "camera_vfov_deg");
  check(p.map_size_ratio, 1, 100, "map_size_ratio");
  check(p.gate_frame_m, 0, 10, "gate_frame_m");
  check(p.map_detour_clearance_m, 0, 10, "map_detour_clearance_m");
  check(p.map_hold_pass_radius_m, 0, 100, "map_hold_pass_radius_m");
}

double iou(const GateBox& a, const GateBox& b) {
  const double ix = std::min(a.cx + a.w / 2, b.cx + b.w / 2) - std::max(a.cx - a.w / 2, b.cx - b.w / 2);
  const double iy = std::min(a.cy + a.h / 2, b.cy + b.h / 2) - std::max(a.cy - a.h / 2, b.cy - b.h / 2);
  if (ix <= 0 || iy <= 0) return 0;
  const double inter = ix * iy;
  return inter / (area(a) + area(b) - inter);
}

RacePlanner::RacePlanner(const PlannerParams& params) : params_(params) { validate(params_); }

void RacePlanner::set_map(GateMap map) {
  validate(map);
  if (map.gates.size() != params_.gate_count) {
    throw std::invalid_argument(fmt::format("planner: the gate map has {} gates, gate_count is {}",
                                            map.gates.size(), params_.gate_count));
  }
  map_ = std::move(map);
}

void RacePlanner::on_pose(const MapPose& pose) {
  if (!has_map()) return;
  // A jump (an estimator reset, or the first pose after a default one) is not a path.
  const bool jump = pose_ && std::hypot(pose.north - pose_->north, pose.east - pose_->east,
                                        pose.down - pose_->down) > kMaxPoseStepM;
  if (pose_ && !jump && !last_.finished) {
    // The plane map_passage_after_m behind the gate: turning for the next gate while still in
    // the opening would swing the drone into the frame.
    MappedGate behind = map_.gates[last_.gate_index];
    behind.north += params_.map_passage_after_m * std::cos(behind.yaw);
    behind.east += params_.map_passage_after_m * std::sin(behind.yaw);
    if (crossed(behind, *pose_, pose, params_.map_passage_margin_m)) map_passed_ = true;
  }
  pose_ = pose;
}

bool RacePlanner::where_map_expects(const GateBox& box) const {
  const MappedGate& gate = map_.gates[last_.gate_index];
  const double distance = std::hypot(gate.north - pose_->north, gate.east - pose_->east);
  const double deg = std::numbers::pi / 180;
  const double tolerance =
      params_.map_bearing_tol_deg * deg + std::atan2(params_.map_radius_m, std::max(distance, 0.1));
  const double seen = box_bearing(box.cx, params_.image_width, params_.camera_hfov_deg * deg);
  if (std::abs(wrap_angle(seen - bearing_to(gate, *pose_))) > tolerance) return false;
  // Its height (a gate's height does not shrink when it is seen at an angle) from the map's
  // distance, give or take map_radius_m and a factor map_size_ratio: a close gate just passed,
  // seen from behind in the same direction as a far next one, is far too large.
  const double fy = 0.5 * params_.image_height / std::tan(0.5 * params_.camera_vfov_deg * deg);
  const double outer = gate.inner_m + 2 * params_.gate_frame_m;
  const double tallest = fy * outer / std::max(distance - params_.map_radius_m, 0.3) * params_.map_size_ratio;
  const double shortest = fy * outer / (distance + params_.map_radius_m) / params_.map_size_ratio;
  const double h = std::min(box.h, static_cast<double>(params_.image_height));
  return h <= tallest && (h >= shortest || h >= 0.95 * params_.image_height);
}

bool RacePlanner::near_mapped_gate() const {
  if (!has_map() || !pose_) return true;  // no map: the hold alone decides
  const MappedGate& g = map_.gates[last_.gate_index];
  return std::hypot(g.north - pose_->north, g.east - pose_->east, g.down - pose_->down) <=
         params_.map_hold_pass_radius_m;
}

bool RacePlanner::mapped_gate_ahead() const {
  if (!has_map() || !pose_) return false;
  return along_normal(map_.gates[last_.gate_index], pose_->north, pose_->east) < 0 && near_mapped_gate();
}

std::optional<MappedGate> RacePlanner::detour() const {
  if (!has_map() || !pose_ || last_.gates_passed == 0 || map_.gates.size() < 2 || last_.finished) return {};
  const size_t n_gates = map_.gates.size();
  const MappedGate& passed = map_.gates[(last_.gate_index + n_gates - 1) % n_gates];
  const MappedGate& next = map_.gates[last_.gate_index];
  const double s_pose = along_normal(passed, pose_->north, pose_->east);
  const double s_next = along_normal(passed, next.north, next.east);
  if (!(s_pose > 0 && s_next < 0)) return {};  // the next gate is not back through the passed one's plane
  const double t = s_pose / (s_pose - s_next);
  const double across_next = across_normal(passed, next.north, next.east);
  const double u = (1 - t) * across_normal(passed, pose_->north, pose_->east) + t * across_next;
  const double half = 0.5 * passed.inner_m + params_.gate_frame_m;
  if (std::abs(u) >= half + params_.map_detour_clearance_m) return {};  // the way is clear of its frame
  const double side = u != 0 ? std::copysign(1.0, u) : std::copysign(1.0, across_next);
  const double out = half + 2 * params_.map_detour_clearance_m, back = -0.3;
  const double nn = std::cos(passed.yaw), ne = std::sin(passed.yaw);  // normal
  MappedGate waypoint = passed;  // beside the frame, just back on the entry side
  waypoint.north = passed.north + back * nn - side * out * ne;
  waypoint.east = passed.east + back * ne + side * out * nn;
  return waypoint;
}

const TargetDecision& RacePlanner::with_bearing() {
  last_.next_gate_bearing.reset();
  last_.next_gate_distance.reset();
  if (has_map() && pose_ && !last_.finished) {
    const MappedGate& next = map_.gates[last_.gate_index];
    last_.next_gate_distance = std::hypot(next.north - pose_->north, next.east - pose_->east);
    const std::optional<MappedGate> around = detour();
    last_.next_gate_bearing = bearing_to(around ? *around : next, *pose_);
  }
  return last_;
}

bool RacePlanner::valid(const GateBox& b) const {
  const double W = params_.image_width, H = params_.image_height;
  const bool finite = std::isfinite(b.cx) && std::isfinite(b.cy) && std::isfinite(b.w) &&
                      std::isfinite(b.h) && std::isfinite(b.score);
  return finite && b.w > 0 && b.h > 0 && b.w <= 2 * W && b.h <= 2 * H && b.cx >= 0 &&
         b.cx <= W && b.cy >= 0 && b.cy <= H && b.score >= 0 && b.score <= 1;
}

bool RacePlanner::close(const GateBox& b) const {
  const double image = static_cast<double>(params_.image_width) * params_.image_height;
  return std::min(area(b), image) >= params_.close_area_fraction * image;
}

std::optional<GateBox> RacePlanner::associated(std::span<const GateBox> boxes,
                                               const GateBox& to) const {
  std::optional<GateBox> best;
  double best_iou = -1, best_dist = 1e300;
  for (const GateBox& b : boxes) {
    const double o = iou(b, to);
    const double d = std::hypot(b.cx - to.cx, b.cy - to.cy);
    const double ratio = std::max(area(b), area(to)) / std::min(area(b), area(to));
    if (ratio > params_.association_area_ratio) continue;
    if (o < params_.association_iou && d >= params_.association_px) continue;
    if (o > best_iou || (o == best_iou && d < best_dist)) {
      best = b;
      best_iou = o;
      best_dist = d;
    }
  }
  return best;
}

void RacePlanner::pass_gate() {
  ++counters_.passages;
  ++last_.gates_passed;
  last_.gate_index = last_.gates_passed % params_.gate_count;
  last_.lap = last_.gates_passed / params_.gate_count;
  last_.finished = last_.gates_passed >= params_.gate_count * params_.laps;
  target_.reset();
}

TargetDecision RacePlanner::on_window(int64_t t_ns, std::span<const GateBox> boxes) {
  if (have_time_ && t_ns < last_t_ns_) {
    ++counters_.rejected_windows;
    return last_;
  }
  have_time_ = true;
  last_t_ns_ = t_ns;
  ++counters_.windows;
  std::vector<GateBox> ok;
  for (const GateBox& b : boxes) {
    if (!valid(b)) {
      ++counters_.rejected_boxes;
    } else if (b.score >= params_.min_score) {
      ok.push_back(b);
    }
  }
  last_.t_ns = t_ns;
  last_.detection_count = static_cast<uint32_t>(ok.size());
  last_.age_s = 0;
  if (last_.finished) {
    last_.state = TargetState::Searching;
    last_.target.reset();
    return with_bearing();
  }
  if (map_passed_) {  // through the mapped gate: passed now, whether it is still in view or not
    map_passed_ = false;
    ++counters_.map_passages;
    pass_gate();
    candidate_.reset();
    candidate_hits_ = 0;
    last_.state = TargetState::Passed;
    last_.target.reset();
    return with_bearing();
  }

  if (detour()) {  // around the frame of the gate just passed first: no target until clear
    ++counters_.detour_windows;
    target_.reset();
    candidate_.reset();
    candidate_hits_ = 0;
    last_.state = TargetState::Searching;
    last_.target.reset();
    return with_bearing();
  }

  if (target_) {
    if (auto same = associated(ok, *target_)) {
      target_ = same;
      target_close_ = close(*same);
      last_seen_ns_ = t_ns;
      last_.state = TargetState::Tracking;
      last_.target = target_;
      return with_bearing();
    }
    const double age = static_cast<double>(t_ns - last_seen_ns_) * 1e-9;
    // With a map, a close gate still ahead (within reach, before its plane) stays held past
    // hold_s: the crossing will pass it (a slow approach outlasts the hold).
    const bool still_ahead = target_close_ && mapped_gate_ahead();
    if (age <= (target_close_ ? params_.hold_s : params_.lost_s) || still_ahead) {
      last_.state = TargetState::Holding;
      last_.target = target_;
      last_.age_s = age;
      return with_bearing();
    }
    if (target_close_ && near_mapped_gate()) {
      pass_gate();
      last_.state = TargetState::Passed;
      last_.target.reset();
      return with_bearing();
    }
    if (target_close_) ++counters_.map_refused_passages;
    ++counters_.drops;
    target_.reset();
  }

  if (has_map()) {  // only where the map puts the next gate (nowhere before the first pose)
    const size_t before = ok.size();
    std::erase_if(ok, [this](const GateBox& b) { return !pose_ || !where_map_expects(b); });
    counters_.map_rejected_boxes += before - ok.size();
  }
  acquire(ok, t_ns);
  return with_bearing();
}

void RacePlanner::acquire(std::span<const GateBox> boxes, int64_t t_ns) {
  // No target: the paper's rule, the largest box, once confirmed.
  std::optional<GateBox> pick;
  if (candidate_) pick = associated(boxes, *candidate_);
  if (pick) {
    ++candidate_hits_;
  } else {
    const auto largest = std::max_element(boxes.begin(), boxes.end(),
                                          [](const GateBox& a, const GateBox& b) { return area(a) < area(b); });
    if (largest != boxes.end()) pick = *largest;
    candidate_hits_ = pick ? 1 : 0;
  }
  candidate_ = pick;
  last_.state = TargetState::Searching;
  last_.target.reset();
  if (!pick || candidate_hits_ < params_.confirm_windows) return;
  ++counters_.acquisitions;
  target_ = *pick;
  candidate_.reset();
  candidate_hits_ = 0;
  target_close_ = close(*target_);
  last_seen_ns_ = t_ns;
  last_.state = TargetState::Tracking;
  last_.target = target_;
}

}  // namespace evrace::planner
