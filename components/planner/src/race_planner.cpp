#include "evrace/planner/race_planner.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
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
}

double iou(const GateBox& a, const GateBox& b) {
  const double ix = std::min(a.cx + a.w / 2, b.cx + b.w / 2) - std::max(a.cx - a.w / 2, b.cx - b.w / 2);
  const double iy = std::min(a.cy + a.h / 2, b.cy + b.h / 2) - std::max(a.cy - a.h / 2, b.cy - b.h / 2);
  if (ix <= 0 || iy <= 0) return 0;
  const double inter = ix * iy;
  return inter / (area(a) + area(b) - inter);
}

RacePlanner::RacePlanner(const PlannerParams& params) : params_(params) { validate(params_); }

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
    return last_;
  }

  if (target_) {
    if (auto same = associated(ok, *target_)) {
      target_ = same;
      target_close_ = close(*same);
      last_seen_ns_ = t_ns;
      last_.state = TargetState::Tracking;
      last_.target = target_;
      return last_;
    }
    const double age = static_cast<double>(t_ns - last_seen_ns_) * 1e-9;
    if (age <= (target_close_ ? params_.hold_s : params_.lost_s)) {
      last_.state = TargetState::Holding;
      last_.target = target_;
      last_.age_s = age;
      return last_;
    }
    if (target_close_) {
      pass_gate();
      last_.state = TargetState::Passed;
      last_.target.reset();
      return last_;
    }
    ++counters_.drops;
    target_.reset();
  }

  acquire(ok, t_ns);
  return last_;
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
