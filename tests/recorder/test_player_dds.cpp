// The Player over real DDS: bag -> raw writers -> typed subscribers. Bytes, order, QoS from the
// offered profiles, remapping, topic filter, offset/duration, and the real ROS 2 .db3 bag
// (event_array_msgs/EventArray, mono) played as EventPacket whose events decode.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "bag_test_util.hpp"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/events/codec.hpp"
#include "evrace/recorder/player.hpp"
#include "evrace/recorder/rosbag_writer.hpp"
#include "recorder_test_util.hpp"

namespace evrace::recorder {
namespace {

using bag::test::TempDir;
using EventPacketPubSub = event_camera_msgs::msg::EventPacketPubSubType;
using TwistPubSub = geometry_msgs::msg::TwistStampedPubSubType;

class PlayerDds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { core::set_intraprocess_delivery(false); }
  static void TearDownTestSuite() { core::set_intraprocess_delivery(true); }
};

constexpr uint64_t kT0 = 1'700'000'000'000'000'000ull;

// 100 event packets 1 ms apart (reliable) and a twist every 10th (best effort).
std::filesystem::path write_bag(const TempDir& dir) {
  const auto folder = dir / "bag";
  RosbagWriterOptions o;
  o.folder = folder;
  o.sync_chunks = false;
  o.chunk_size_bytes = 32 * 1024;
  RosbagWriter w(o);
  bag::OfferedQos reliable;
  bag::OfferedQos best_effort;
  best_effort.reliability = bag::Reliability::BestEffort;
  best_effort.depth = 5;
  const int ev = w.add_topic(bag::test::kEventsTopic, "event_camera_msgs/msg/EventPacket", bag::offered_qos_yaml({reliable}));
  const int tw = w.add_topic(bag::test::kTwistTopic, "geometry_msgs/msg/TwistStamped", bag::offered_qos_yaml({best_effort}));
  for (int i = 0; i < 100; ++i) {
    w.write(ev, kT0 + uint64_t(i) * 1'000'000, kT0, bag::test::event_packet_cdr(i));
    if (i % 10 == 0) w.write(tw, kT0 + uint64_t(i) * 1'000'000 + 1, kT0, bag::test::twist_cdr(i));
  }
  w.close();
  return folder;
}

struct Received {
  std::mutex mutex;
  std::vector<uint64_t> seqs;
  std::vector<std::vector<uint8_t>> payloads;
};

TEST_F(PlayerDds, GivenBag_WhenPlayedAfap_ThenSubscriberGetsEveryMessageInOrderWithRecordedQos) {
  TempDir dir("play_all");
  const auto folder = write_bag(dir);
  core::Participant sub_participant(test::participant("listener"));
  Received got;
  core::Subscriber<EventPacketPubSub> sub(
      sub_participant, bag::test::kEventsTopic,
      [&](event_camera_msgs::msg::EventPacket& m) {
        std::lock_guard lock(got.mutex);
        got.seqs.push_back(m.seq());
        got.payloads.push_back(m.events());
      },
      core::profiles::reliable_reader, core::QosLookup::fallback_only);
  PlayerOptions po;
  po.afap = true;
  po.wait_for_matched_s = 10;
  po.topics = {bag::test::kEventsTopic};
  Player player(folder, po, test::participant("player"));
  ASSERT_TRUE(sub.wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_EQ(player.outputs().size(), 1u);
  EXPECT_TRUE(player.outputs()[0].reliable);
  EXPECT_EQ(player.outputs()[0].profile, core::profiles::reliable_writer);
  std::atomic<bool> stop{false};
  const PlayerCounters c = player.play(stop);
  EXPECT_EQ(c.published, 100u);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard lock(got.mutex);
  ASSERT_EQ(got.seqs.size(), 100u);
  // Each payload equals what was recorded (decoded with the generated type here).
  for (int i = 0; i < 100; ++i) {
    event_camera_msgs::msg::EventPacket expected;
    EventPacketPubSub type;
    std::vector<uint8_t> cdr = bag::test::event_packet_cdr(i);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(cdr.size()));
    std::copy(cdr.begin(), cdr.end(), payload.data);
    payload.length = static_cast<uint32_t>(cdr.size());
    ASSERT_TRUE(type.deserialize(&payload, &expected));
    EXPECT_EQ(got.seqs[size_t(i)], expected.seq()) << i;
    EXPECT_EQ(got.payloads[size_t(i)], expected.events()) << i;
  }
}

TEST_F(PlayerDds, GivenRemapOffsetAndDuration_WhenPlayed_ThenOnlyThatWindowArrivesOnTheNewName) {
  TempDir dir("play_window");
  const auto folder = write_bag(dir);
  core::Participant sub_participant(test::participant("listener"));
  std::atomic<int> count{0};
  core::Subscriber<TwistPubSub> sub(
      sub_participant, "/remapped/cmd", [&](geometry_msgs::msg::TwistStamped&) { ++count; },
      core::profiles::sensor_reader, core::QosLookup::fallback_only);
  PlayerOptions po;
  po.rate = 10;  // 100 ms of bag in about 10 ms
  po.start_offset_s = 0.020;  // twists at 0, 10, ... 90 ms: skip 0 and 10
  po.duration_s = 0.050;      // keep 20..69 ms: 5 twists
  po.topics = {bag::test::kTwistTopic};
  po.wait_for_matched_s = 10;
  core::ParticipantOptions pp = test::participant("player");
  pp.remaps = {std::string(bag::test::kTwistTopic) + ":=/remapped/cmd"};
  Player player(folder, po, pp);
  ASSERT_TRUE(sub.wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_EQ(player.outputs().size(), 1u);
  EXPECT_EQ(player.outputs()[0].topic, "/remapped/cmd");
  EXPECT_FALSE(player.outputs()[0].reliable);  // recorded best effort
  std::atomic<bool> stop{false};
  const PlayerCounters c = player.play(stop);
  EXPECT_EQ(c.published, 5u);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(count.load(), 5);
}

TEST_F(PlayerDds, GivenUnknownTopicFilter_WhenPlayerCreated_ThenErrorNamesTopic) {
  TempDir dir("play_bad");
  const auto folder = write_bag(dir);
  PlayerOptions po;
  po.topics = {"/nope"};
  try {
    Player player(folder, po, test::participant("player"));
    FAIL();
  } catch (const bag::BagError& e) {
    EXPECT_NE(std::string(e.what()).find("/nope"), std::string::npos) << e.what();
  }
}

TEST_F(PlayerDds, GivenRealRos2Db3Bag_WhenPlayedAsEventPacket_ThenEventsDecode) {
  const std::filesystem::path real = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real/rosbag2_mono_cd";
  if (!std::filesystem::exists(real)) GTEST_SKIP() << "no " << real;
  core::Participant sub_participant(test::participant("listener"));
  std::mutex mutex;
  std::vector<events::Event> decoded;
  uint64_t packets = 0;
  auto decoder = events::make_decoder(events::Encoding::Mono, {0, 0});
  core::Subscriber<EventPacketPubSub> sub(
      sub_participant, "/event_camera/events",
      [&](event_camera_msgs::msg::EventPacket& m) {
        std::lock_guard lock(mutex);
        ++packets;
        EXPECT_EQ(m.encoding(), "mono");
        decoder->decode(m.events(), m.time_base(), decoded);
      },
      core::profiles::sensor_reader, core::QosLookup::fallback_only);
  PlayerOptions po;
  po.afap = true;
  po.wait_for_matched_s = 10;
  Player player(real, po, test::participant("player"));
  // Best effort: the subscriber must have matched too, or the first sample may be sent before.
  ASSERT_TRUE(sub.wait_for_matched(1, std::chrono::seconds(10)));
  EXPECT_EQ(player.outputs().at(0).type, "event_camera_msgs/msg/EventPacket");
  // The bag has no offered_qos_profiles: the XML profile named after the topic applies.
  EXPECT_EQ(player.outputs().at(0).profile, "/event_camera/events");
  std::atomic<bool> stop{false};
  EXPECT_EQ(player.play(stop).published, 2u);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard lock(mutex);
  EXPECT_EQ(packets, 2u);
  ASSERT_FALSE(decoded.empty());
  for (size_t i = 1; i < decoded.size(); ++i) EXPECT_GE(decoded[i].t_ns, decoded[i - 1].t_ns);
}

}  // namespace
}  // namespace evrace::recorder
