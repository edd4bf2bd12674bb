// The Recorder over real DDS (two participants in this process, intraprocess delivery off so the
// samples cross the SHM transport): discovery, reliable/best-effort matching, raw bytes kept,
// offered QoS recorded, topic selection.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

#include "bag_test_util.hpp"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/bag_reader.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/bag/rosbag2_metadata.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/recorder/recorder.hpp"
#include "recorder_test_util.hpp"

namespace evrace::recorder {
namespace {

using bag::test::TempDir;
using EventPacketPubSub = event_camera_msgs::msg::EventPacketPubSubType;
using TwistPubSub = geometry_msgs::msg::TwistStampedPubSubType;

class RecorderDds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { core::set_intraprocess_delivery(false); }
  static void TearDownTestSuite() { core::set_intraprocess_delivery(true); }
};

event_camera_msgs::msg::EventPacket packet(uint64_t seq) {
  event_camera_msgs::msg::EventPacket p;
  p.header().frame_id("cam");
  p.width(240);
  p.height(180);
  p.seq(seq);
  p.encoding("evt3");
  p.events(std::vector<uint8_t>(1000 + seq % 7, static_cast<uint8_t>(seq)));
  return p;
}

std::vector<uint8_t> cdr_of(event_camera_msgs::msg::EventPacket p) {
  EventPacketPubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&p)());
  type.serialize(&p, &payload);
  return {payload.data, payload.data + payload.length};
}

RecorderParams params_for(const std::filesystem::path& folder) {
  RecorderParams p;
  p.output = folder.string();
  p.sync_chunks = false;
  p.diagnostics_period_s = 0;
  return p;
}

TEST_F(RecorderDds, GivenReliableWriter_WhenRecorded_ThenEveryMessageStoredByteForByteWithReliableQos) {
  TempDir dir("rec_reliable");
  const auto folder = dir / "bag";
  RecorderParams params = params_for(folder);
  params.topics = {"/evrace_test/events"};
  Recorder rec(params, test::participant("recorder"));
  rec.start();
  core::Participant pub_participant(test::participant("talker"));
  core::Publisher<EventPacketPubSub> pub(pub_participant, "/evrace_test/events", core::profiles::reliable_writer,
                                         core::QosLookup::fallback_only);
  ASSERT_TRUE(rec.wait_for_topics(1, std::chrono::seconds(10)));
  ASSERT_TRUE(pub.wait_for_matched(1, std::chrono::seconds(10)));
  constexpr int kCount = 300;
  for (int i = 0; i < kCount; ++i) ASSERT_TRUE(pub.publish(packet(uint64_t(i))));
  pub.dds()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  rec.stop();
  EXPECT_EQ(rec.counters().messages, uint64_t(kCount));
  EXPECT_EQ(rec.counters().dropped, 0u);

  const bag::BagMetadata m = bag::read_metadata(folder);
  ASSERT_EQ(m.topics_with_message_count.size(), 1u);
  const bag::TopicInfo& t = m.topics_with_message_count[0];
  EXPECT_EQ(t.topic_metadata.name, "/evrace_test/events");
  EXPECT_EQ(t.topic_metadata.type, "event_camera_msgs/msg/EventPacket");
  EXPECT_EQ(t.message_count, uint64_t(kCount));
  const auto qos = bag::parse_offered_qos_yaml(t.topic_metadata.offered_qos_profiles, "metadata");
  ASSERT_EQ(qos.size(), 1u);
  EXPECT_EQ(qos[0].reliability, bag::Reliability::Reliable);
  EXPECT_EQ(qos[0].durability, bag::Durability::Volatile);

  auto reader = bag::open_bag(folder);
  bag::BagMessage msg;
  uint64_t i = 0;
  while (reader->next(msg)) {
    // RTPS pads serialized data to 4 bytes (zeros); decoders ignore the tail.
    const std::vector<uint8_t> expected = cdr_of(packet(i));
    ASSERT_EQ(msg.data.size(), (expected.size() + 3) / 4 * 4) << "message " << i;
    ASSERT_TRUE(std::equal(expected.begin(), expected.end(), msg.data.begin())) << "message " << i;
    for (size_t k = expected.size(); k < msg.data.size(); ++k) ASSERT_EQ(msg.data[k], 0) << "message " << i;
    ++i;
  }
  EXPECT_EQ(i, uint64_t(kCount));
}

TEST_F(RecorderDds, GivenAPublisherRunningFirst_WhenTheRecorderStartsAfterIt_ThenItIsSubscribedEveryTime) {
  // The recorder's discovery listener used to be set after its participant, its diagnostics
  // participant and its bag writer were created: a writer discovered in between was never
  // recorded (the main job lost /planner/target). With diagnostics on (the slow path), 8 times.
  core::Participant pub_participant(test::participant("talker"));
  core::Publisher<TwistPubSub> pub(pub_participant, "/evrace_test/first", core::profiles::default_writer,
                                   core::QosLookup::fallback_only);
  for (int run = 0; run < 8; ++run) {
    TempDir dir("rec_first_" + std::to_string(run));
    RecorderParams params = params_for(dir / "bag");
    params.topics = {"/evrace_test/first"};
    params.diagnostics_period_s = 1.0;
    Recorder rec(params, test::participant("recorder"));
    rec.start();
    EXPECT_TRUE(rec.wait_for_topics(1, std::chrono::seconds(10))) << "run " << run;
    rec.stop();
  }
}

TEST_F(RecorderDds, GivenBestEffortWriterAndOtherTopics_WhenRecordingANamespace_ThenOnlyItIsRecordedAsBestEffort) {
  TempDir dir("rec_ns");
  const auto folder = dir / "bag";
  RecorderParams params = params_for(folder);
  params.namespaces = {"/evrace_test/ctl"};
  Recorder rec(params, test::participant("recorder"));
  rec.start();
  core::Participant pub_participant(test::participant("talker"));
  core::Publisher<TwistPubSub> twist(pub_participant, "/evrace_test/ctl/cmd_vel", core::profiles::sensor_writer,
                                     core::QosLookup::fallback_only);
  core::Publisher<EventPacketPubSub> other(pub_participant, "/evrace_test/events", core::profiles::reliable_writer,
                                           core::QosLookup::fallback_only);
  ASSERT_TRUE(rec.wait_for_topics(1, std::chrono::seconds(10)));
  ASSERT_TRUE(twist.wait_for_matched(1, std::chrono::seconds(10)));
  geometry_msgs::msg::TwistStamped t;
  for (int i = 0; i < 20; ++i) {
    t.twist().linear().x(i);
    twist.publish(t);
    other.publish(packet(uint64_t(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  rec.stop();
  const auto topics = rec.topics();
  ASSERT_EQ(topics.size(), 1u);
  EXPECT_EQ(topics[0].name, "/evrace_test/ctl/cmd_vel");
  EXPECT_EQ(topics[0].type, "geometry_msgs/msg/TwistStamped");
  EXPECT_FALSE(topics[0].reliable);
  EXPECT_EQ(other.matched(), 0);
  const bag::BagMetadata m = bag::read_metadata(folder);
  ASSERT_EQ(m.topics_with_message_count.size(), 1u);
  const auto qos = bag::parse_offered_qos_yaml(m.topics_with_message_count[0].topic_metadata.offered_qos_profiles, "m");
  EXPECT_EQ(qos.at(0).reliability, bag::Reliability::BestEffort);
  // Same host, SHM, 2 ms apart: nothing should be lost even best effort.
  EXPECT_EQ(m.topics_with_message_count[0].message_count, 20u);
}

TEST_F(RecorderDds, GivenExistingBagFolder_WhenRecorderCreated_ThenErrorNamesIt) {
  TempDir dir("rec_exists");
  bag::test::write_bytes(dir / "x", {1});
  EXPECT_THROW({ Recorder r(params_for(dir.path()), test::participant("recorder")); }, bag::BagError);
}

}  // namespace
}  // namespace evrace::recorder
