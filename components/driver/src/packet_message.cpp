#include "evrace/driver/packet_message.hpp"

#include "evrace/core/time_msg.hpp"

namespace evrace::driver {

void fill_message(Packet& packet, int64_t stamp_ns, const PacketMeta& meta,
                  event_camera_msgs::msg::EventPacket& msg) {
  msg.header().stamp(core::to_time_msg(stamp_ns));
  msg.header().frame_id(meta.frame_id);
  msg.width(meta.resolution.width);
  msg.height(meta.resolution.height);
  msg.seq(packet.seq);
  msg.time_base(packet.time_base_ns);
  msg.encoding(meta.encoding);
  msg.is_bigendian(false);
  msg.events().swap(packet.payload);
}

}  // namespace evrace::driver
