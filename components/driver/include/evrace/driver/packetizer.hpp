#pragma once
// Cuts an event stream into EventPacket payloads, by sensor time (e.g. 1 ms) or by event count.
// Events arrive in chunks of any size; a packet may span chunk boundaries.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "evrace/events/codec.hpp"
#include "evrace/events/event.hpp"

namespace evrace::driver {

struct PacketizerConfig {
  int64_t period_ns = 1'000'000;   // cut by time when > 0: windows [k*period, (k+1)*period)
  uint64_t events_per_packet = 0;  // cut by count when > 0 (then period_ns must be 0)
  events::Encoding encoding = events::Encoding::Evt3;  // evt3 or mono
};

// Throws std::invalid_argument naming the bad field and value.
void validate(const PacketizerConfig& config);

struct Packet {
  uint64_t seq = 0;           // 0, 1, 2, ... in publishing order
  uint64_t time_base_ns = 0;  // the encoder's time base (mono: sensor time of the first event)
  int64_t first_t_ns = 0;     // sensor time of the first and last event
  int64_t last_t_ns = 0;
  int64_t due_t_ns = 0;       // sensor time at which the packet is complete (window end, or last event)
  uint64_t event_count = 0;
  std::vector<uint8_t> payload;
};

struct PacketizerStats {
  uint64_t packets = 0;
  uint64_t events = 0;           // events in emitted packets
  uint64_t time_backwards = 0;   // events dropped: earlier than the event before them
  uint64_t encode_errors = 0;    // packets dropped because the encoder refused them
  uint64_t encode_dropped_events = 0;
};

class Packetizer {
 public:
  explicit Packetizer(const PacketizerConfig& config);  // validates

  // Adds events; every packet completed by them is appended to out. Time windows without any
  // event produce no packet.
  void push(std::span<const events::Event> events, std::vector<Packet>& out);
  // Emits the pending partial packet, if any (end of stream).
  void flush(std::vector<Packet>& out);

  const PacketizerStats& stats() const { return stats_; }
  const PacketizerConfig& config() const { return config_; }

 private:
  void close_packet(int64_t due_t_ns, std::vector<Packet>& out);

  PacketizerConfig config_;
  std::unique_ptr<events::PacketEncoder> encoder_;
  std::vector<events::Event> pending_;
  bool have_window_ = false;
  int64_t window_end_ns_ = 0;
  bool have_last_ = false;
  int64_t last_t_ns_ = 0;
  uint64_t next_seq_ = 0;
  PacketizerStats stats_;
};

}  // namespace evrace::driver
