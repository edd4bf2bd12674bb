#pragma once
// The truth boxes of one window (SPEC.md section 5): the boxes at the window's middle time.
// Label ticks come at a fixed rate (100 Hz in evrace's simulator) while a 10,000-event window
// lasts a few milliseconds, so most windows hold no tick: a rule that only looked inside the
// window labelled a third of them empty with a gate in view. Every consumer (training,
// evaluation, the demo's scoring) labels through this one function.
//
// Policies:
//  - interpolate (default): each track interpolated linearly between the two consecutive ticks
//    around the middle; a track seen at only one of them is taken if that tick is the nearer;
//  - nearest: all boxes of the tick nearest the middle (ties: the earlier tick);
//  - inside: the old rule, only ticks inside [first, last], nearest the middle (for re-scoring
//    numbers made before the fix).
// A tick counts only within half a label period of the middle (or inside the window): a gap in
// the box file is a tick with no gate in view, so a window there is labelled empty.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "evrace/events/boxes.hpp"

namespace evrace::events {

enum class LabelPolicy { Interpolate, Nearest, Inside };

std::string_view label_policy_name(LabelPolicy policy);  // "interpolate", "nearest", "inside"
std::optional<LabelPolicy> parse_label_policy(std::string_view name);

// The label period of a box file sorted by time: the smallest positive gap between two distinct
// tick times; 0 when the file has fewer than two ticks.
int64_t label_period_us(std::span<const Box> sorted_boxes);

struct LabelRule {
  LabelPolicy policy = LabelPolicy::Interpolate;
  int64_t period_us = 0;  // label_period_us() of the file; 0: only ticks inside the window count
  size_t max_labels = 15;
};

// The truth of the window [first_t_us, last_t_us]. `sorted_boxes` sorted by t_us (stable).
// Boxes keep their track_id; an interpolated box carries the middle time as t_us.
std::vector<Box> window_truth(std::span<const Box> sorted_boxes, int64_t first_t_us, int64_t last_t_us,
                              const LabelRule& rule);

}  // namespace evrace::events
