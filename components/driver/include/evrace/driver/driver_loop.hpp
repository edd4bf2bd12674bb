#pragma once
// The driver without DDS: source -> (loop) -> packetizer -> pacer -> sink. DriverNode runs it on its
// worker thread with a sink that publishes; tests and tools run it with any sink.

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "evrace/driver/clock.hpp"
#include "evrace/driver/event_source.hpp"
#include "evrace/driver/pacer.hpp"
#include "evrace/driver/packetizer.hpp"

namespace evrace::driver {

struct DriverLoopConfig {
  PacketizerConfig packets;
  PaceMode mode = PaceMode::RealTime;
  double rate = 1.0;                 // speed factor for PaceMode::Scaled
  bool loop = false;                 // restart the source at its end, time continuing
  size_t read_chunk_events = 16384;  // events read from the source at a time
};

// Counters readable from another thread while the loop runs (diagnostics).
struct DriverLoopCounters {
  std::atomic<uint64_t> packets{0};
  std::atomic<uint64_t> events{0};
  std::atomic<uint64_t> bytes{0};
  std::atomic<uint64_t> loops{0};            // times the source was restarted
  std::atomic<uint64_t> dropped_events{0};   // time going backwards, encoder refusals
  std::atomic<uint64_t> late_packets{0};     // released more than 1 ms after their due time
  std::atomic<int64_t> max_lateness_ns{0};
};

class DriverLoop {
 public:
  // Called for each packet when it is due; stamp_ns is the header stamp (host time of the
  // packet's first event; as fast as possible: the release time).
  using Sink = std::function<void(Packet& packet, int64_t stamp_ns)>;

  DriverLoop(EventSource& source, const DriverLoopConfig& config, Clock& clock);

  // Runs until the source ends (returns true) or stop becomes true (returns false). Throws what
  // the source throws (events::FormatError for a corrupt file).
  bool run(const Sink& sink, const std::atomic<bool>& stop);

  const DriverLoopCounters& counters() const { return counters_; }
  const DriverLoopConfig& config() const { return config_; }

 private:
  int64_t loop_shift_ns(int64_t pass_first_ns, int64_t pass_last_ns) const;
  bool emit(std::vector<Packet>& packets, const Sink& sink, const std::atomic<bool>& stop);

  EventSource& source_;
  DriverLoopConfig config_;
  Clock& clock_;
  Pacer pacer_;
  Packetizer packetizer_;
  DriverLoopCounters counters_;
};

}  // namespace evrace::driver
