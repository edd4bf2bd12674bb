// The CDR test vector of INTEROP.md: our generated EventPacket must produce ROS 2's bytes.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "cdr_helpers.hpp"
#include "event_camera_msgs/msg/EventPacket.h"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"

namespace evrace::msgs::test {
namespace {

using event_camera_msgs::msg::EventPacket;
using event_camera_msgs::msg::EventPacketPubSubType;

const std::vector<std::uint8_t> kInteropVector{
    0x00, 0x01, 0x00, 0x00, 0x00, 0xf1, 0x53, 0x65, 0x7b, 0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00,
    0x63, 0x61, 0x6d, 0x00, 0xe0, 0x01, 0x00, 0x00, 0x80, 0x02, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0xe8, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x05, 0x00, 0x00, 0x00,
    0x6d, 0x6f, 0x6e, 0x6f, 0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x00, 0x00, 0x05, 0x00, 0x00, 0x00,
    0x14, 0x00, 0x0a, 0x80};

// One "mono" event as INTEROP.md defines it: little-endian p<<63 | y<<48 | x<<32 | dt.
std::vector<std::uint8_t> mono_event(std::uint64_t p, std::uint64_t y, std::uint64_t x, std::uint64_t dt)
{
  const std::uint64_t word = p << 63 | y << 48 | x << 32 | dt;
  std::vector<std::uint8_t> bytes(8);
  for (int i = 0; i < 8; ++i) {
    bytes[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(word >> (8 * i));
  }
  return bytes;
}

EventPacket interop_packet()
{
  EventPacket m;
  m.header().stamp().sec(1700000000);
  m.header().stamp().nanosec(123);
  m.header().frame_id("cam");
  m.height(480);
  m.width(640);
  m.seq(7);
  m.time_base(1000);
  m.encoding("mono");
  m.is_bigendian(false);
  m.events(mono_event(1, 10, 20, 5));
  return m;
}

TEST(CdrVector, GivenInteropEventPacket_WhenSerialised_ThenBytesMatchInteropMdExactly)
{
  const auto bytes = serialize<EventPacketPubSubType>(interop_packet());
  EXPECT_EQ(bytes.size(), 68U);
  EXPECT_EQ(bytes, kInteropVector);
}

TEST(CdrVector, GivenInteropBytes_WhenDeserialised_ThenEveryFieldIsRecovered)
{
  EventPacket m;
  ASSERT_TRUE(deserialize<EventPacketPubSubType>(kInteropVector, m));
  EXPECT_EQ(m.header().stamp().sec(), 1700000000);
  EXPECT_EQ(m.header().stamp().nanosec(), 123U);
  EXPECT_EQ(m.header().frame_id(), "cam");
  EXPECT_EQ(m.height(), 480U);
  EXPECT_EQ(m.width(), 640U);
  EXPECT_EQ(m.seq(), 7U);
  EXPECT_EQ(m.time_base(), 1000U);
  EXPECT_EQ(m.encoding(), "mono");
  EXPECT_FALSE(m.is_bigendian());
  EXPECT_EQ(m.events(), mono_event(1, 10, 20, 5));
  EXPECT_TRUE(m == interop_packet());
}

TEST(CdrVector, GivenEveryTruncationOfTheVector_WhenDeserialised_ThenRejectedWithoutCrash)
{
  // Every prefix lacks at least part of the events sequence: it must be rejected, never
  // yield a packet with garbage or missing events.
  for (std::size_t n = 4; n < kInteropVector.size(); ++n) {
    const std::vector<std::uint8_t> prefix(kInteropVector.begin(),
                                           kInteropVector.begin() + static_cast<std::ptrdiff_t>(n));
    EventPacket m;
    EXPECT_FALSE(deserialize<EventPacketPubSubType>(prefix, m)) << "prefix of " << n << " bytes accepted";
  }
}

TEST(CdrVector, GivenEventsLengthBeyondPayload_WhenDeserialised_ThenRejected)
{
  auto corrupt = kInteropVector;
  corrupt[56] = 0xff;  // events length 0x000000ff > the 8 bytes that follow
  EventPacket m;
  EXPECT_FALSE(deserialize<EventPacketPubSubType>(corrupt, m));
  corrupt[56] = 0xff;
  corrupt[57] = corrupt[58] = corrupt[59] = 0xff;  // 4 GiB: must not try to allocate it
  EXPECT_FALSE(deserialize<EventPacketPubSubType>(corrupt, m));
}

}  // namespace
}  // namespace evrace::msgs::test
