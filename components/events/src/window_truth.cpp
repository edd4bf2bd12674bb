#include "evrace/events/window_truth.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>

namespace evrace::events {

namespace {

using BoxIt = std::span<const Box>::iterator;

struct Tick {
  BoxIt begin;
  BoxIt end;
  int64_t t_us() const { return static_cast<int64_t>(begin->t_us); }
  bool empty() const { return begin == end; }
};

// The boxes with time exactly t (a tick), from `from` on.
Tick tick_at(BoxIt from, BoxIt last) {
  if (from == last) return {last, last};
  const uint64_t t = from->t_us;
  return {from, std::find_if(from, last, [t](const Box& b) { return b.t_us != t; })};
}

// Track ids that occur exactly once in a tick (only those can be followed to the next tick).
std::map<uint32_t, const Box*> unique_tracks(const Tick& tick) {
  std::map<uint32_t, const Box*> once;
  std::map<uint32_t, int> count;
  for (BoxIt it = tick.begin; it != tick.end; ++it) {
    ++count[it->track_id];
    once[it->track_id] = &*it;
  }
  for (const auto& [id, n] : count) {
    if (n > 1) once.erase(id);
  }
  return once;
}

void append(std::vector<Box>& out, const Tick& tick, size_t max_labels) {
  for (BoxIt it = tick.begin; it != tick.end && out.size() < max_labels; ++it) out.push_back(*it);
}

float lerp(float a, float b, double alpha) {
  return static_cast<float>(static_cast<double>(a) + alpha * (static_cast<double>(b) - static_cast<double>(a)));
}

}  // namespace

std::string_view label_policy_name(LabelPolicy policy) {
  switch (policy) {
    case LabelPolicy::Interpolate: return "interpolate";
    case LabelPolicy::Nearest: return "nearest";
    case LabelPolicy::Inside: return "inside";
  }
  return "?";
}

std::optional<LabelPolicy> parse_label_policy(std::string_view name) {
  for (LabelPolicy p : {LabelPolicy::Interpolate, LabelPolicy::Nearest, LabelPolicy::Inside}) {
    if (name == label_policy_name(p)) return p;
  }
  return std::nullopt;
}

int64_t label_period_us(std::span<const Box> sorted_boxes) {
  int64_t best = 0;
  for (size_t i = 1; i < sorted_boxes.size(); ++i) {
    const int64_t gap = static_cast<int64_t>(sorted_boxes[i].t_us) - static_cast<int64_t>(sorted_boxes[i - 1].t_us);
    if (gap > 0 && (best == 0 || gap < best)) best = gap;
  }
  return best;
}

std::vector<Box> window_truth(std::span<const Box> sorted_boxes, int64_t first_t_us, int64_t last_t_us,
                              const LabelRule& rule) {
  std::vector<Box> out;
  if (last_t_us < first_t_us || first_t_us < 0 || sorted_boxes.empty()) return out;
  // Distances are doubled to stay in integers: |2 t - (first + last)|.
  const int64_t mid2 = first_t_us + last_t_us;
  auto distance2 = [mid2](const Tick& t) { return std::abs(2 * t.t_us() - mid2); };
  auto counts = [&](const Tick& t) {
    if (t.empty()) return false;
    const bool inside = t.t_us() >= first_t_us && t.t_us() <= last_t_us;
    if (rule.policy == LabelPolicy::Inside) return inside;
    return inside || distance2(t) <= rule.period_us;
  };

  // The last tick at or before the middle and the first after it.
  const auto after_mid = std::upper_bound(sorted_boxes.begin(), sorted_boxes.end(), mid2,
                                          [](int64_t m2, const Box& b) { return m2 < 2 * static_cast<int64_t>(b.t_us); });
  Tick before{sorted_boxes.end(), sorted_boxes.end()};
  if (after_mid != sorted_boxes.begin()) {
    const uint64_t t = std::prev(after_mid)->t_us;
    const auto start = std::lower_bound(sorted_boxes.begin(), after_mid, t,
                                        [](const Box& b, uint64_t v) { return b.t_us < v; });
    before = {start, after_mid};
  }
  const Tick after = tick_at(after_mid, sorted_boxes.end());
  // The Inside rule may reach further than the two ticks around the middle, but the nearest
  // tick inside the window is always one of them.
  const bool use_before = counts(before);
  const bool use_after = counts(after);
  const bool before_nearer = !after.empty() && !before.empty() ? distance2(before) <= distance2(after) : !before.empty();

  const bool consecutive = !before.empty() && !after.empty() && rule.period_us > 0 &&
                           2 * (after.t_us() - before.t_us()) <= 3 * rule.period_us;
  if (rule.policy == LabelPolicy::Interpolate && consecutive) {
    const Tick& nearer = before_nearer ? before : after;
    const std::map<uint32_t, const Box*> from = unique_tracks(before);
    const std::map<uint32_t, const Box*> to = unique_tracks(after);
    const double alpha = (0.5 * static_cast<double>(mid2) - static_cast<double>(before.t_us())) /
                         static_cast<double>(after.t_us() - before.t_us());
    for (BoxIt it = nearer.begin; it != nearer.end && out.size() < rule.max_labels; ++it) {
      const auto a = from.find(it->track_id);
      const auto b = to.find(it->track_id);
      if (a == from.end() || b == to.end()) {
        out.push_back(*it);  // seen at one tick only (entering or leaving the view), or ambiguous
        continue;
      }
      Box box = *a->second;
      box.t_us = static_cast<uint64_t>(mid2 / 2);
      box.x = lerp(a->second->x, b->second->x, alpha);
      box.y = lerp(a->second->y, b->second->y, alpha);
      box.w = lerp(a->second->w, b->second->w, alpha);
      box.h = lerp(a->second->h, b->second->h, alpha);
      out.push_back(box);
    }
    return out;
  }
  if (use_before && (!use_after || before_nearer)) {
    append(out, before, rule.max_labels);
  } else if (use_after) {
    append(out, after, rule.max_labels);
  }
  return out;
}

}  // namespace evrace::events
