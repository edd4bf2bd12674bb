// In-process DDS test: DriverNode publishes a short recording, a Subscriber on a second participant
// receives every packet (reliable profile), and the decoded events equal the file's events.
#include <gtest/gtest.h>

#include <thread>
#include <unistd.h>

#include "diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/driver/driver_node.hpp"
#include "evrace/driver/file_source.hpp"
#include "evrace/driver/packet_monitor.hpp"
#include "evrace/events/files.hpp"
#include "test_helpers.hpp"

namespace evrace::driver {
namespace {

using EventPacketPubSub = event_camera_msgs::msg::EventPacketPubSubType;

std::vector<events::Event> recording() {
  std::vector<events::Event> out;
  for (int i = 0; i < 6000; ++i) {  // 30 ms at 200 kev/s
    events::Event e;
    e.t_ns = int64_t{1000} * (5000 + i * 5);
    e.x = static_cast<uint16_t>((13 * i) % 240);
    e.y = static_cast<uint16_t>((7 * i) % 180);
    e.p = static_cast<uint8_t>((i / 5) % 2);
    out.push_back(e);
  }
  return out;
}

// Unique per process: tests of other processes on the host never see each other's packets.
std::string unique_topic(const std::string& what) {
  return "/evrace_test/driver_" + what + "_" + std::to_string(::getpid());
}

class DriverNodeDds : public ::testing::TestWithParam<std::string> {};

TEST_P(DriverNodeDds, GivenAShortFile_WhenPublishedReliably_ThenTheSubscriberDecodesEveryEvent) {
  test::TempDir dir;
  const auto path = dir.path() / "short_td.dat";
  const auto events = recording();
  {
    auto writer = events::open_writer(path, {240, 180});
    writer->write(events);
    writer->close();
  }
  DriverParams params;
  params.source = "file";
  params.file = path.string();
  params.encoding = GetParam();
  params.mode = "rate";
  params.rate = 3.0;  // 10 ms of wall time
  params.topic = unique_topic(GetParam());
  params.frame_id = "test_camera";

  DriverNodeOptions options;
  options.fallback_profile = core::profiles::reliable_writer;
  options.lookup = core::QosLookup::fallback_only;
  options.diagnostics = false;
  DriverNode node(params, nullptr, options);

  core::ParticipantOptions sub_options;
  sub_options.node_name = "driver_test_subscriber";
  core::Participant sub_participant(sub_options);
  PacketMonitor monitor(/*keep_events=*/true);
  std::mutex mutex;
  std::vector<event_camera_msgs::msg::EventPacket> received;
  core::Subscriber<EventPacketPubSub> subscriber(
      sub_participant, params.topic,
      [&](const event_camera_msgs::msg::EventPacket& msg) {
        monitor.on_packet(msg, core::now_ns());
        std::lock_guard lock(mutex);
        received.push_back(msg);
      },
      core::profiles::reliable_reader, core::QosLookup::fallback_only);
  ASSERT_TRUE(node.wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(subscriber.wait_for_matched(1, std::chrono::seconds(10)));

  node.start();
  ASSERT_TRUE(node.wait_finished(std::chrono::seconds(10)));
  EXPECT_EQ(node.error(), nullptr);
  const uint64_t published = node.counters().packets.load();
  EXPECT_EQ(published, 30U);  // 1 ms packets over 30 ms
  for (int i = 0; i < 500 && monitor.totals().packets < published; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  node.stop();
  node.stop();  // idempotent
  // What evrace drive does before it exits: the reliable reader has acknowledged every packet.
  EXPECT_TRUE(node.wait_for_acknowledgments(std::chrono::seconds(5)));

  const MonitorTotals totals = monitor.totals();
  EXPECT_EQ(totals.packets, published);
  EXPECT_EQ(totals.seq_gaps, 0U);
  EXPECT_EQ(totals.decode_drops, 0U);
  EXPECT_EQ(monitor.events(), events);
  std::lock_guard lock(mutex);
  ASSERT_FALSE(received.empty());
  for (size_t i = 0; i < received.size(); ++i) {
    const auto& msg = received[i];
    EXPECT_EQ(msg.seq(), i);
    EXPECT_EQ(msg.encoding(), GetParam());
    EXPECT_EQ(msg.width(), 240U);
    EXPECT_EQ(msg.height(), 180U);
    EXPECT_FALSE(msg.is_bigendian());
    EXPECT_EQ(msg.header().frame_id(), "test_camera");
    if (i > 0) {
      // 1 ms of sensor time at rate 3 is 1/3 ms of host time between stamps
      const int64_t d = (int64_t{msg.header().stamp().sec()} - received[i - 1].header().stamp().sec()) *
                            1'000'000'000 +
                        (int64_t{msg.header().stamp().nanosec()} -
                         int64_t{received[i - 1].header().stamp().nanosec()});
      EXPECT_NEAR(static_cast<double>(d), 1e6 / 3.0, 1.0);
    }
  }
  if (GetParam() == "mono") {
    EXPECT_EQ(received.front().time_base(), 5'000'000U);  // sensor time of the first event
  }
}

INSTANTIATE_TEST_SUITE_P(Encodings, DriverNodeDds, ::testing::Values("mono", "evt3"));

TEST(DriverNode, GivenDiagnosticsOn_WhenRunning_ThenAStatusForTheEventStreamIsPublished) {
  DriverParams params;
  params.synthetic.duration_s = 0.5;
  params.diagnostics_period_s = 0.05;
  params.topic = unique_topic("diagnostics");
  DriverNode node(params);

  core::ParticipantOptions sub_options;
  sub_options.node_name = "driver_test_diagnostics";
  core::Participant sub_participant(sub_options);
  std::mutex mutex;
  bool seen = false;
  std::string values;
  core::Subscriber<diagnostic_msgs::msg::DiagnosticArrayPubSubType> subscriber(
      sub_participant, "/diagnostics", [&](const diagnostic_msgs::msg::DiagnosticArray& msg) {
        std::lock_guard lock(mutex);
        for (const auto& status : msg.status()) {
          if (status.hardware_id() != "evrace_driver") continue;
          for (const auto& kv : status.values()) {
            if (kv.key() == "count_total" && kv.value() != "0") {
              seen = true;
              values = status.name();
            }
          }
        }
      });
  node.start();
  ASSERT_TRUE(node.wait_finished(std::chrono::seconds(10)));
  for (int i = 0; i < 200; ++i) {
    {
      std::lock_guard lock(mutex);
      if (seen) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  node.stop();
  std::lock_guard lock(mutex);
  EXPECT_TRUE(seen) << "no DiagnosticStatus from evrace_driver with a non-zero count_total";
  EXPECT_NE(values.find("events"), std::string::npos) << values;
}

TEST(DriverNode, GivenAMissingFile_WhenConstructed_ThenFormatErrorBeforeAnyDdsEntity) {
  DriverParams params;
  params.source = "file";
  params.file = "/nonexistent/evrace/none_td.dat";
  EXPECT_THROW(DriverNode{params}, events::FormatError);
}

}  // namespace
}  // namespace evrace::driver
