#pragma once
// The subscription side of the live detector, without DDS: decodes each EventPacket (decoder by
// its encoding string: evt3, mono, libcaer), watches seq (gaps = lost packets, going back = a
// publisher restart) and feeds the WindowAssembler, which also breaks the sequence on time jumps
// and resolution changes. Never throws on bad packets: they are counted.
//
// Window stamps: header.stamp is the host time of the packet's first event (driver convention),
// so a window's stamp = header.stamp + (last event time - packet's first event time), the host
// time of the window's last event.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "event_camera_msgs/msg/EventPacket.h"
#include "evrace/detector/window_assembler.hpp"
#include "evrace/events/codec.hpp"

namespace evrace::detector {

struct IntakeCounters {
  uint64_t packets = 0;
  uint64_t events = 0;            // decoded
  uint64_t seq_gaps = 0;          // packets missing between received seq numbers
  uint64_t seq_restarts = 0;      // seq went backwards or repeated
  uint64_t unknown_encoding = 0;  // packets skipped: encoding not evt3/mono/libcaer
  uint64_t decode_drops = 0;      // events/words the decoders rejected
};

class PacketIntake {
 public:
  PacketIntake(size_t window_events, int64_t max_gap_ns);

  // Decodes one packet and appends the windows it completes to `out` (frame_id from the packet).
  void on_packet(const event_camera_msgs::msg::EventPacket& msg, std::vector<WindowJob>& out);

  const IntakeCounters& counters() const { return counters_; }
  const AssemblerCounters& assembler() const { return assembler_.counters(); }
  // Sequence resets of every kind (seq gaps and restarts, time jumps, resolution changes).
  uint64_t sequence_breaks() const;

 private:
  WindowAssembler assembler_;
  std::map<std::string, std::unique_ptr<events::PacketDecoder>> decoders_;
  events::Resolution decoder_resolution_;
  std::vector<events::Event> scratch_;
  bool have_seq_ = false;
  uint64_t last_seq_ = 0;
  IntakeCounters counters_;
};

}  // namespace evrace::detector
