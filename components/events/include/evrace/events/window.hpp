#pragma once
// Slicing an event stream into windows (SPEC.md section 1): N consecutive events (the paper's
// N = 10,000, no overlap) or fixed durations. Events arrive in chunks of any size (decoded packets,
// file reads); a window that lies inside one chunk is handed out as a span into that chunk,
// only events that straddle chunk boundaries are copied (at most one window's worth).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "evrace/events/event.hpp"

namespace evrace::events {

struct Window {
  std::span<const Event> events;  // valid only during the callback
  uint64_t index = 0;             // 0, 1, 2, ... per windower (time windows: grid index)
  int64_t first_t_ns = 0;         // time of the first event (0 for an empty window)
  int64_t last_t_ns = 0;          // time of the last event (0 for an empty window)
  // Count windows: [first_t_ns, last_t_ns]. Time windows: the grid cell [start_ns, end_ns).
  int64_t start_ns = 0;
  int64_t end_ns = 0;
};

using WindowCallback = std::function<void(const Window&)>;

inline constexpr size_t kDefaultWindowEvents = 10'000;

// Non-overlapping windows of exactly window_events events. finish() drops the trailing partial
// window (the paper's file reading) and returns how many events it dropped.
class CountWindower {
 public:
  explicit CountWindower(size_t window_events = kDefaultWindowEvents);  // throws if 0

  void push(std::span<const Event> events, const WindowCallback& on_window);
  size_t finish();                                  // drops and returns the pending events
  size_t pending() const { return buffer_.size(); }  // events waiting for their window
  size_t window_events() const { return window_events_; }
  uint64_t windows_emitted() const { return next_index_; }

 private:
  void emit(std::span<const Event> events, const WindowCallback& on_window);

  size_t window_events_;
  std::vector<Event> buffer_;
  uint64_t next_index_ = 0;
};

// Windows of a fixed duration on a grid anchored at the first event's time:
// window k holds the events with origin + k*d <= t < origin + (k+1)*d. A window is complete
// when an event at or after its end arrives. Events older than the current window (time went
// backwards) are kept in the current window and counted in late_events().
class TimeWindower {
 public:
  // emit_empty: also hand out windows that hold no event (a gap in the stream), so that a
  // consumer that keeps state per window sees every grid cell. Throws if duration_us <= 0.
  explicit TimeWindower(int64_t duration_us, bool emit_empty = false);

  void push(std::span<const Event> events, const WindowCallback& on_window);
  // Emits the current window if emit_partial, else drops it; returns the events it held.
  size_t finish(const WindowCallback& on_window, bool emit_partial = false);
  size_t pending() const { return buffer_.size(); }
  uint64_t late_events() const { return late_events_; }
  int64_t duration_ns() const { return duration_ns_; }

 private:
  void emit(std::span<const Event> events, const WindowCallback& on_window);
  void advance_to(int64_t t_ns, const WindowCallback& on_window);

  int64_t duration_ns_;
  bool emit_empty_;
  bool started_ = false;
  int64_t origin_ns_ = 0;
  uint64_t index_ = 0;  // grid index of the current window
  std::vector<Event> buffer_;
  uint64_t late_events_ = 0;
};

}  // namespace evrace::events
