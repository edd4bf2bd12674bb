#pragma once
// Subscriber-side view of an EventPacket stream, shared by `evrace echo`, `evrace demo` and
// `evrace bench transport`: decodes each packet (decoder chosen by its encoding string), counts
// sequence gaps (lost packets) and decode drops, and measures latency = receive time - header.stamp
// (both on the host's system clock, so only meaningful on one host or with synchronised clocks).
// Given the sample's DDS stamps (core::SampleMeta) it also measures the transport-only latency =
// reception - source timestamp: without the packet period and the publisher's own delays.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "event_camera_msgs/msg/EventPacket.h"
#include "evrace/core/sample_meta.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/events/codec.hpp"

namespace evrace::driver {

struct MonitorTotals {
  uint64_t packets = 0;
  uint64_t events = 0;          // decoded
  uint64_t bytes = 0;           // payload bytes
  uint64_t seq_gaps = 0;        // packets missing between received seq numbers
  uint64_t seq_restarts = 0;    // seq went backwards (a publisher restarted)
  uint64_t decode_drops = 0;    // events/words the decoder rejected
  uint64_t unknown_encoding = 0;  // packets with an encoding we cannot decode
  uint64_t first_seq = 0;
  uint64_t last_seq = 0;
  events::Resolution resolution;
  std::string encoding;
};

// One status line: "1000 packets/s   1.500 Mev/s | lost 0 | latency p50 1.02 p99 1.31 max 1.9 ms | decode drops 0".
std::string format_status(const core::StatsSnapshot& window, uint64_t lost_in_window,
                          uint64_t decode_drops_in_window);
// The same with the transport-only latency after the end-to-end one:
// "... | latency p50 1.02 p99 1.31 max 1.9 ms | transport p50 0.05 p99 0.12 ms | ...".
std::string format_status(const core::StatsSnapshot& window, const core::StatsSnapshot& transport,
                          uint64_t lost_in_window, uint64_t decode_drops_in_window);
// A width x height character picture of events (denser = darker), e.g. the gate of the demo.
std::string render_ascii(const std::vector<events::Event>& events, events::Resolution resolution,
                         int columns, int rows);

class PacketMonitor {
 public:
  // keep_events: also keep the decoded events (tests); otherwise they are dropped after counting.
  explicit PacketMonitor(bool keep_events = false);
  // Also keep the most recent max_events decoded events (for a picture of the stream).
  void keep_recent(size_t max_events);

  // Called from the DDS listener thread.
  void on_packet(const event_camera_msgs::msg::EventPacket& msg, int64_t receive_ns);
  // Same, also recording the transport latency from the sample's DDS stamps.
  void on_packet(const event_camera_msgs::msg::EventPacket& msg, int64_t receive_ns,
                 const core::SampleMeta& meta);

  // Rate and latency of the window since the last call (per second status lines).
  core::StatsSnapshot take_window(int64_t monotonic_now_ns);
  // Rate and latency over the whole run.
  core::StatsSnapshot take_whole(int64_t monotonic_now_ns);
  // The same for the transport latency (reception - source timestamp); empty (no latency
  // samples) unless packets came with their SampleMeta.
  core::StatsSnapshot take_transport_window(int64_t monotonic_now_ns);
  core::StatsSnapshot take_transport_whole(int64_t monotonic_now_ns);
  MonitorTotals totals() const;
  std::vector<events::Event> events() const;
  std::vector<events::Event> recent_events() const;

 private:
  mutable std::mutex mutex_;
  bool keep_events_;
  std::map<std::string, std::unique_ptr<events::PacketDecoder>> decoders_;
  std::vector<events::Event> scratch_;
  std::vector<events::Event> kept_;
  size_t recent_max_ = 0;
  std::deque<events::Event> recent_;
  bool have_seq_ = false;
  MonitorTotals totals_;
  core::RateLatencyStats window_;
  core::RateLatencyStats whole_;
  core::RateLatencyStats transport_window_;
  core::RateLatencyStats transport_whole_;
};

}  // namespace evrace::driver
