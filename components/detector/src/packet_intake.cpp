#include "evrace/detector/packet_intake.hpp"

#include "evrace/core/time_msg.hpp"

namespace evrace::detector {

PacketIntake::PacketIntake(size_t window_events, int64_t max_gap_ns)
    : assembler_(window_events, max_gap_ns) {}

uint64_t PacketIntake::sequence_breaks() const {
  const AssemblerCounters& a = assembler_.counters();
  return a.breaks + a.time_jumps + a.resolution_changes;
}

void PacketIntake::on_packet(const event_camera_msgs::msg::EventPacket& msg,
                             std::vector<WindowJob>& out) {
  ++counters_.packets;
  const uint64_t seq = msg.seq();
  if (have_seq_ && seq != last_seq_ + 1) {
    if (seq > last_seq_) {
      counters_.seq_gaps += seq - last_seq_ - 1;
    } else {
      ++counters_.seq_restarts;
      decoders_.clear();  // a new stream: evt3 time state starts over
    }
    assembler_.break_sequence();
  }
  have_seq_ = true;
  last_seq_ = seq;

  const events::Resolution resolution{msg.width(), msg.height()};
  if (!(resolution == decoder_resolution_)) {
    decoders_.clear();
    decoder_resolution_ = resolution;
  }
  auto it = decoders_.find(msg.encoding());
  if (it == decoders_.end()) {
    const auto encoding = events::parse_encoding(msg.encoding());
    if (!encoding) {
      ++counters_.unknown_encoding;
      assembler_.break_sequence();  // its events are missing from the stream
      return;
    }
    it = decoders_.emplace(msg.encoding(), events::make_decoder(*encoding, resolution)).first;
  }
  scratch_.clear();
  const events::DecodeStats stats = it->second->decode(msg.events(), msg.time_base(), scratch_);
  counters_.events += stats.events;
  counters_.decode_drops += stats.dropped() + stats.bad_words;
  if (scratch_.empty()) return;

  const int64_t host_offset = core::from_time_msg(msg.header().stamp()) - scratch_.front().t_ns;
  const size_t first_new = out.size();
  assembler_.push(scratch_, resolution, host_offset, out);
  for (size_t i = first_new; i < out.size(); ++i) out[i].frame_id = msg.header().frame_id();
}

}  // namespace evrace::detector
