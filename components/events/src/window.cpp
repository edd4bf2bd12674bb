// Count and time windowers: spans into the caller's chunk where possible, a copy only for the
// events of a window that started in an earlier chunk.

#include "evrace/events/window.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace evrace::events {

CountWindower::CountWindower(size_t window_events) : window_events_(window_events) {
  if (window_events == 0) throw std::invalid_argument("CountWindower: window_events must be > 0");
}

void CountWindower::emit(std::span<const Event> events, const WindowCallback& on_window) {
  Window w;
  w.events = events;
  w.index = next_index_++;
  w.first_t_ns = events.front().t_ns;
  w.last_t_ns = events.back().t_ns;
  w.start_ns = w.first_t_ns;
  w.end_ns = w.last_t_ns;
  on_window(w);
}

void CountWindower::push(std::span<const Event> events, const WindowCallback& on_window) {
  size_t i = 0;
  if (!buffer_.empty()) {  // complete the window begun in an earlier chunk
    const size_t take = std::min(window_events_ - buffer_.size(), events.size());
    buffer_.insert(buffer_.end(), events.begin(), events.begin() + static_cast<ptrdiff_t>(take));
    i = take;
    if (buffer_.size() < window_events_) return;
    emit(buffer_, on_window);
    buffer_.clear();
  }
  while (events.size() - i >= window_events_) {
    emit(events.subspan(i, window_events_), on_window);
    i += window_events_;
  }
  buffer_.assign(events.begin() + static_cast<ptrdiff_t>(i), events.end());
}

size_t CountWindower::finish() {
  const size_t dropped = buffer_.size();
  buffer_.clear();
  return dropped;
}

TimeWindower::TimeWindower(int64_t duration_us, bool emit_empty)
    : duration_ns_(duration_us * 1000), emit_empty_(emit_empty) {
  if (duration_us <= 0) {
    throw std::invalid_argument(
        fmt::format("TimeWindower: duration_us must be > 0, got {}", duration_us));
  }
}

void TimeWindower::emit(std::span<const Event> events, const WindowCallback& on_window) {
  Window w;
  w.events = events;
  w.index = index_;
  w.start_ns = origin_ns_ + static_cast<int64_t>(index_) * duration_ns_;
  w.end_ns = w.start_ns + duration_ns_;
  if (!events.empty()) {
    w.first_t_ns = events.front().t_ns;
    w.last_t_ns = events.back().t_ns;
  }
  on_window(w);
}

// Moves the current window to the one holding t_ns (empty windows in between if asked for).
void TimeWindower::advance_to(int64_t t_ns, const WindowCallback& on_window) {
  const auto target = static_cast<uint64_t>((t_ns - origin_ns_) / duration_ns_);
  if (emit_empty_) {
    for (++index_; index_ < target; ++index_) emit({}, on_window);
  }
  index_ = target;
}

void TimeWindower::push(std::span<const Event> events, const WindowCallback& on_window) {
  size_t run_start = 0;  // first event of the current window inside this chunk
  for (size_t i = 0; i < events.size(); ++i) {
    const int64_t t = events[i].t_ns;
    if (!started_) {
      started_ = true;
      origin_ns_ = t;
      index_ = 0;
    }
    const int64_t start = origin_ns_ + static_cast<int64_t>(index_) * duration_ns_;
    if (t < start) {
      ++late_events_;
      continue;
    }
    if (t < start + duration_ns_) continue;
    // Event i closes the current window, which holds buffer_ + events[run_start, i).
    const std::span<const Event> run = events.subspan(run_start, i - run_start);
    if (buffer_.empty()) {
      emit(run, on_window);
    } else {
      buffer_.insert(buffer_.end(), run.begin(), run.end());
      emit(buffer_, on_window);
      buffer_.clear();
    }
    advance_to(t, on_window);
    run_start = i;
  }
  buffer_.insert(buffer_.end(), events.begin() + static_cast<ptrdiff_t>(run_start), events.end());
}

size_t TimeWindower::finish(const WindowCallback& on_window, bool emit_partial) {
  const size_t held = buffer_.size();
  if (emit_partial && !buffer_.empty()) emit(buffer_, on_window);
  buffer_.clear();
  started_ = false;  // a later push starts a new grid
  index_ = 0;
  return held;
}

}  // namespace evrace::events
