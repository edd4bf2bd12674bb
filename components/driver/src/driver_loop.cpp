#include "evrace/driver/driver_loop.hpp"

#include <stdexcept>

#include <fmt/core.h>

namespace evrace::driver {

namespace {
constexpr int64_t kLateThresholdNs = 1'000'000;
}

// Looping shifts each pass past the previous one so time never goes backwards. Cutting by time,
// the shift is a whole number of periods so every pass is cut into the same packets.
int64_t DriverLoop::loop_shift_ns(int64_t pass_first_ns, int64_t pass_last_ns) const {
  const int64_t span = pass_last_ns - pass_first_ns + 1;
  const int64_t period = config_.packets.period_ns;
  if (period > 0) {
    return (span + period - 1) / period * period;
  }
  return span - 1 + 1000;
}

DriverLoop::DriverLoop(EventSource& source, const DriverLoopConfig& config, Clock& clock)
    : source_(source),
      config_(config),
      clock_(clock),
      pacer_(config.mode, config.rate, clock),
      packetizer_(config.packets) {
  if (config_.read_chunk_events == 0) {
    throw std::invalid_argument(
        fmt::format("driver loop: read_chunk_events must be > 0, not {}", config_.read_chunk_events));
  }
}

bool DriverLoop::run(const Sink& sink, const std::atomic<bool>& stop) {
  std::vector<events::Event> chunk;
  std::vector<Packet> ready;
  int64_t offset_ns = 0;
  bool have_first = false;
  int64_t pass_first_ns = 0;
  int64_t pass_last_ns = 0;
  uint64_t pass_events = 0;
  while (!stop.load()) {
    if (!source_.read(chunk, config_.read_chunk_events)) {
      if (!config_.loop || pass_events == 0) {
        packetizer_.flush(ready);
        emit(ready, sink, stop);
        return !stop.load();
      }
      offset_ns += loop_shift_ns(pass_first_ns, pass_last_ns);
      have_first = false;
      pass_events = 0;
      source_.rewind();
      counters_.loops.fetch_add(1);
      continue;
    }
    if (chunk.empty()) {
      continue;
    }
    if (!have_first) {
      have_first = true;
      pass_first_ns = chunk.front().t_ns;
    }
    pass_last_ns = chunk.back().t_ns;
    pass_events += chunk.size();
    if (offset_ns != 0) {
      for (events::Event& e : chunk) {
        e.t_ns += offset_ns;
      }
    }
    const uint64_t dropped_before =
        packetizer_.stats().time_backwards + packetizer_.stats().encode_dropped_events;
    packetizer_.push(chunk, ready);
    const uint64_t dropped_after =
        packetizer_.stats().time_backwards + packetizer_.stats().encode_dropped_events;
    counters_.dropped_events.fetch_add(dropped_after - dropped_before);
    if (!emit(ready, sink, stop)) {
      return false;
    }
  }
  return false;
}

bool DriverLoop::emit(std::vector<Packet>& packets, const Sink& sink,
                      const std::atomic<bool>& stop) {
  for (Packet& packet : packets) {
    const int64_t stamp = pacer_.host_time_ns(packet.first_t_ns);  // anchors on the first packet
    if (!pacer_.wait_until(packet.due_t_ns, stop)) {
      packets.clear();
      return false;
    }
    const int64_t lateness = pacer_.last_lateness_ns();
    if (lateness > kLateThresholdNs) {
      counters_.late_packets.fetch_add(1);
    }
    if (lateness > counters_.max_lateness_ns.load()) {
      counters_.max_lateness_ns.store(lateness);
    }
    counters_.packets.fetch_add(1);
    counters_.events.fetch_add(packet.event_count);
    counters_.bytes.fetch_add(packet.payload.size());
    // The sink may take the payload (swap it into a message) to avoid a copy.
    sink(packet, config_.mode == PaceMode::AsFastAsPossible ? clock_.now_ns() : stamp);
  }
  packets.clear();
  return true;
}

}  // namespace evrace::driver
