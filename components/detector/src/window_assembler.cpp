#include "evrace/detector/window_assembler.hpp"

#include <fmt/core.h>

#include <stdexcept>

namespace evrace::detector {

WindowAssembler::WindowAssembler(size_t window_events, int64_t max_gap_ns, bool reset_on_time_jump)
    : windower_(window_events), max_gap_ns_(max_gap_ns), reset_on_time_jump_(reset_on_time_jump) {
  if (max_gap_ns <= 0) {
    throw std::invalid_argument(fmt::format("window assembler: max_gap_ns = {} (must be > 0)", max_gap_ns));
  }
}

void WindowAssembler::discard_pending() {
  counters_.discarded_events += windower_.finish();
  reset_next_ = true;
}

void WindowAssembler::break_sequence() {
  ++counters_.breaks;
  discard_pending();
}

size_t WindowAssembler::finish() {
  const size_t n = windower_.finish();
  counters_.discarded_events += n;
  return n;
}

void WindowAssembler::push(std::span<const events::Event> events, events::Resolution sensor,
                           int64_t host_offset_ns, std::vector<WindowJob>& out) {
  if (events.empty()) return;
  if (!(sensor == sensor_)) {
    if (sensor_.known() || have_last_) {
      ++counters_.resolution_changes;
      discard_pending();
    }
    sensor_ = sensor;
  }
  // Split the chunk at every time jump: each run is continuous in time.
  size_t begin = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    const int64_t t = events[i].t_ns;
    if (have_last_ && (t < last_t_ns_ || t - last_t_ns_ > max_gap_ns_)) {
      ++counters_.time_jumps;
      if (reset_on_time_jump_) {
        push_run(events.subspan(begin, i - begin), host_offset_ns, out);
        begin = i;
        discard_pending();
      }
    }
    have_last_ = true;
    last_t_ns_ = t;
  }
  push_run(events.subspan(begin), host_offset_ns, out);
}

void WindowAssembler::push_run(std::span<const events::Event> run, int64_t host_offset_ns,
                               std::vector<WindowJob>& out) {
  if (run.empty()) return;
  windower_.push(run, [&](const events::Window& w) {
    WindowJob job;
    job.events.assign(w.events.begin(), w.events.end());
    job.sensor = sensor_;
    job.index = next_index_++;
    job.first_t_ns = w.first_t_ns;
    job.last_t_ns = w.last_t_ns;
    job.stamp_ns = w.last_t_ns + host_offset_ns;
    job.reset_before = reset_next_;
    reset_next_ = false;
    ++counters_.windows;
    out.push_back(std::move(job));
  });
}

}  // namespace evrace::detector
