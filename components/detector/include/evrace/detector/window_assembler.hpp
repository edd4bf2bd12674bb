#pragma once
// Cuts a stream of events into the detector's windows (N consecutive events, no overlap) and
// decides where a sequence ends: a pause longer than max_gap or time going backwards (a time
// jump), a new sensor resolution, or a break the caller reports (a seq gap, a restart). The
// events pending at a break are discarded (a window never straddles one) and the next window
// is marked reset_before, so the recurrent state starts from zero there.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "evrace/events/event.hpp"
#include "evrace/events/window.hpp"

namespace evrace::detector {

struct WindowJob {
  std::vector<events::Event> events;
  events::Resolution sensor;
  uint64_t index = 0;       // 0, 1, 2, ... per assembler (also across breaks)
  int64_t first_t_ns = 0;   // sensor time of the first and last event
  int64_t last_t_ns = 0;
  int64_t stamp_ns = 0;     // the last event's time in the caller's clock (live: host time)
  bool reset_before = false;  // start of a sequence: zero the recurrent state first
  int64_t completed_ns = 0;   // monotonic time the window completed (live latency); 0 offline
  std::string frame_id;
};

struct AssemblerCounters {
  uint64_t windows = 0;
  uint64_t time_jumps = 0;          // pauses > max_gap or time going backwards (counted always)
  uint64_t resolution_changes = 0;
  uint64_t breaks = 0;              // break_sequence() calls (seq gaps, restarts, drops)
  uint64_t discarded_events = 0;    // pending events thrown away at a break
};

class WindowAssembler {
 public:
  // window_events >= 1, max_gap_ns > 0; throws std::invalid_argument otherwise.
  // reset_on_time_jump false: jumps are only counted, the sequence goes on (offline evaluation
  // carries the state through a whole recording, as the paper does).
  WindowAssembler(size_t window_events, int64_t max_gap_ns, bool reset_on_time_jump = true);

  // Appends events (in time order) from a sensor of resolution `sensor` and appends every window
  // they complete to `out`. host_offset_ns is added to the last event's time for stamp_ns.
  void push(std::span<const events::Event> events, events::Resolution sensor,
            int64_t host_offset_ns, std::vector<WindowJob>& out);
  // The stream broke (e.g. packets lost): discard pending events; the next window starts a
  // sequence. Counted in breaks.
  void break_sequence();
  // End of input: discards the trailing partial window and returns its event count.
  size_t finish();

  size_t pending() const { return windower_.pending(); }
  size_t window_events() const { return windower_.window_events(); }
  const AssemblerCounters& counters() const { return counters_; }

 private:
  void discard_pending();
  void push_run(std::span<const events::Event> run, int64_t host_offset_ns,
                std::vector<WindowJob>& out);

  events::CountWindower windower_;
  int64_t max_gap_ns_;
  bool reset_on_time_jump_;
  events::Resolution sensor_;
  bool have_last_ = false;
  int64_t last_t_ns_ = 0;
  bool reset_next_ = true;  // the first window starts a sequence
  uint64_t next_index_ = 0;
  AssemblerCounters counters_;
};

}  // namespace evrace::detector
