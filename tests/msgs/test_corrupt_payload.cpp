// Corrupt (not just truncated) payloads: the generated PubSubType throws a catchable Fast CDR
// exception, CheckedPubSubType rejects them; neither crashes nor yields a garbage sample.
#include <gtest/gtest.h>

#include <fastcdr/exceptions/BadParamException.h>

#include "cdr_helpers.hpp"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/msgs/checked_pubsub_type.hpp"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"

namespace evrace::msgs::test {
namespace {

using px4_msgs::msg::OffboardControlMode;
using px4_msgs::msg::OffboardControlModePubSubType;

std::vector<std::uint8_t> offboard_bytes()
{
  OffboardControlMode m;
  m.timestamp(42);
  m.position(true);
  return serialize<OffboardControlModePubSubType>(m);
}

TEST(CorruptPayload, GivenBoolByteNotZeroOrOne_WhenGeneratedTypeDeserialises_ThenBadParamExceptionIsThrown)
{
  auto bytes = offboard_bytes();
  bytes[4 + 8] = 2;  // "position": CDR bools are 0 or 1
  OffboardControlMode m;
  EXPECT_THROW((void)deserialize<OffboardControlModePubSubType>(bytes, m),
               eprosima::fastcdr::exception::BadParamException);
}

TEST(CorruptPayload, GivenBoolByteNotZeroOrOne_WhenCheckedTypeDeserialises_ThenSampleIsRejected)
{
  auto bytes = offboard_bytes();
  bytes[4 + 8] = 2;
  OffboardControlMode m;
  EXPECT_FALSE(deserialize<CheckedPubSubType<OffboardControlModePubSubType>>(bytes, m));
  // A good payload still goes through, and the DDS type name is unchanged.
  EXPECT_TRUE(deserialize<CheckedPubSubType<OffboardControlModePubSubType>>(offboard_bytes(), m));
  EXPECT_TRUE(m.position());
  EXPECT_STREQ(CheckedPubSubType<OffboardControlModePubSubType>().getName(), "px4_msgs::msg::dds_::OffboardControlMode_");
}

TEST(CorruptPayload, GivenUnknownEncapsulationHeader_WhenCheckedTypeDeserialises_ThenSampleIsRejected)
{
  auto bytes = offboard_bytes();
  bytes[1] = 0x7f;  // not CDR_LE/CDR_BE/PL_CDR
  OffboardControlMode m;
  EXPECT_FALSE(deserialize<CheckedPubSubType<OffboardControlModePubSubType>>(bytes, m));
}

TEST(CorruptPayload, GivenTruncatedEventPacket_WhenCheckedTypeDeserialises_ThenSampleIsRejected)
{
  event_camera_msgs::msg::EventPacket p;
  p.encoding("mono");
  p.events(std::vector<std::uint8_t>(64, 0xab));
  auto bytes = serialize<event_camera_msgs::msg::EventPacketPubSubType>(p);
  bytes.resize(bytes.size() - 1);
  event_camera_msgs::msg::EventPacket back;
  EXPECT_FALSE(deserialize<CheckedPubSubType<event_camera_msgs::msg::EventPacketPubSubType>>(bytes, back));
}

}  // namespace
}  // namespace evrace::msgs::test
