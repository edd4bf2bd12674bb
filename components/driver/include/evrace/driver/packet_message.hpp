#pragma once
// Packet -> event_camera_msgs/EventPacket, following the ROS 2 event camera drivers:
//   header.stamp    host time of the packet's first event (see Pacer for the mapping)
//   header.frame_id the frame_id parameter
//   width, height   the source's sensor size
//   seq             0, 1, 2, ... per driver run (gaps at a subscriber = lost packets)
//   time_base       sensor time (ns) of the first event (the encoder's value): mono event time =
//                   time_base + dt; evt3 words carry the time themselves (the ROS README leaves
//                   time_base undefined for evt3)
//   encoding        "evt3" or "mono";  is_bigendian false

#include <cstdint>
#include <string>

#include "event_camera_msgs/msg/EventPacket.h"
#include "evrace/driver/packetizer.hpp"
#include "evrace/events/event.hpp"

namespace evrace::driver {

struct PacketMeta {
  std::string frame_id = "event_camera";
  std::string encoding = "evt3";
  events::Resolution resolution;
};

// Moves packet.payload into msg.events() (packet.payload is left with msg's old buffer).
void fill_message(Packet& packet, int64_t stamp_ns, const PacketMeta& meta,
                  event_camera_msgs::msg::EventPacket& msg);

}  // namespace evrace::driver
