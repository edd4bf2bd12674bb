#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/topic/Topic.hpp>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/diagnostics.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/core/time_msg.hpp"

using namespace evrace::core;
using namespace std::chrono_literals;
using EventPacketType = event_camera_msgs::msg::EventPacketPubSubType;
using DiagnosticArrayType = diagnostic_msgs::msg::DiagnosticArrayPubSubType;

namespace {

// A domain of our own, so parallel test processes never see each other.
int test_domain() { return 1 + static_cast<int>(::getpid() % 230); }

ParticipantOptions options(const std::string& node, const std::string& ns = "/",
                           std::vector<std::string> remaps = {}) {
  ParticipantOptions o;
  o.node_name = node;
  o.ns = ns;
  o.remaps = std::move(remaps);
  o.profiles_file = EVRACE_QOS_FILE;
  o.domain_id = test_domain();
  return o;
}

// Collects samples from the listener thread; waits with a timeout.
template <typename Msg>
struct Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<Msg> items;

  void push(const Msg& m) {
    {
      std::lock_guard lock(mutex);
      items.push_back(m);
    }
    cv.notify_all();
  }
  bool wait_for_count(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex);
    return cv.wait_for(lock, timeout, [&] { return items.size() >= n; });
  }
};

event_camera_msgs::msg::EventPacket make_packet(std::uint64_t seq, std::size_t bytes) {
  event_camera_msgs::msg::EventPacket p;
  p.header().stamp(to_time_msg(1'700'000'000'000'000'123LL));
  p.header().frame_id("cam");
  p.height(480);
  p.width(640);
  p.seq(seq);
  p.time_base(1000);
  p.encoding("evt3");
  p.is_bigendian(false);
  std::vector<std::uint8_t> events(bytes);
  for (std::size_t i = 0; i < bytes; ++i) events[i] = static_cast<std::uint8_t>(i * 7 + seq);
  p.events(std::move(events));
  return p;
}

// Fast DDS's shared-memory transport opens a port file /dev/shm/fastrtps_port<N> per participant
// with N one of the domain's RTPS ports (7400 + 250 d and up). Looking for one of this domain's
// own, rather than counting files, keeps the check true while parallel test processes open and
// close theirs.
bool has_shm_port_of_domain(int domain) {
  const int first = 7400 + 250 * domain;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "fastrtps_port";
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const int port = std::stoi(digits);
    if (port >= first && port < first + 250) return true;
  }
  return false;
}

void round_trip_event_packets(std::string_view writer_profile, std::string_view reader_profile) {
  Participant sender(options("driver"));
  Participant receiver(options("listener"));
  EXPECT_TRUE(has_shm_port_of_domain(test_domain()))
      << "no shared-memory port of domain " << test_domain()
      << " in /dev/shm: evrace_participant has no SHM transport";
  Inbox<event_camera_msgs::msg::EventPacket> inbox;
  Subscriber<EventPacketType> sub(
      receiver, "/evrace_test/events", [&](const auto& m) { inbox.push(m); }, reader_profile,
      QosLookup::fallback_only);
  Publisher<EventPacketType> pub(sender, "/evrace_test/events", writer_profile,
                                 QosLookup::fallback_only);
  ASSERT_TRUE(pub.wait_for_matched(1, 10s));
  ASSERT_TRUE(sub.wait_for_matched(1, 10s));
  // 200 KB: larger than a UDP datagram and the builtin SHM message limit.
  const std::size_t sizes[] = {4, 200'000, 0, 50'000};
  for (std::uint64_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(pub.publish(make_packet(i, sizes[i])));
    std::this_thread::sleep_for(5ms);  // best effort keeps the last 5: stay well below
  }
  ASSERT_TRUE(inbox.wait_for_count(4, 10s)) << "received " << inbox.items.size();
  std::lock_guard lock(inbox.mutex);
  for (std::uint64_t i = 0; i < 4; ++i) {
    const auto expected = make_packet(i, sizes[i]);
    EXPECT_EQ(inbox.items[i], expected) << "packet " << i;
  }
  EXPECT_EQ(sub.received(), 4u);
}

}  // namespace

TEST(DdsRoundTrip,
     GivenTwoParticipants_WhenEventPacketsPublishedBestEffort_ThenIdenticalCopiesArrive) {
  round_trip_event_packets(profiles::sensor_writer, profiles::sensor_reader);
}

TEST(DdsRoundTrip,
     GivenIntraprocessOff_WhenEventPacketsPublishedReliably_ThenTheyCrossTheTransport) {
  set_intraprocess_delivery(false);
  round_trip_event_packets(profiles::reliable_writer, profiles::reliable_reader);
  set_intraprocess_delivery(true);
}

TEST(DdsRoundTrip, GivenDiagnosticsPublisher_WhenPublished_ThenArrayArrivesWithStatusPerStream) {
  Participant node(options("driver"));
  Participant monitor(options("monitor"));
  Inbox<diagnostic_msgs::msg::DiagnosticArray> inbox;
  Subscriber<DiagnosticArrayType> sub(monitor, "/diagnostics",
                                      [&](const auto& m) { inbox.push(m); });
  RateLatencyStats events(64);
  RateLatencyStats decode(64);
  for (int i = 0; i < 10; ++i) events.record(1'000'000);
  decode.add_drop("corrupt", 2);
  DiagnosticsPublisher diag(node, "cam0", 50ms);
  diag.add("events", events);
  diag.add("decode", decode);
  ASSERT_TRUE(sub.wait_for_matched(1, 10s));
  ASSERT_TRUE(diag.wait_for_matched(1, 10s));  // else the first (volatile) array may miss us
  diag.start();
  ASSERT_TRUE(inbox.wait_for_count(2, 10s));
  diag.stop();
  std::lock_guard lock(inbox.mutex);
  const auto& first = inbox.items.front();
  ASSERT_EQ(first.status().size(), 2u);
  EXPECT_EQ(first.status()[0].name(), "driver: events");
  EXPECT_EQ(first.status()[0].hardware_id(), "cam0");
  EXPECT_EQ(first.status()[0].level(), 0);
  EXPECT_EQ(first.status()[1].name(), "driver: decode");
  EXPECT_EQ(first.status()[1].level(), 1);  // drops: WARN
  EXPECT_GT(from_time_msg(first.header().stamp()), 1'672'531'200'000'000'000LL);
  EXPECT_EQ(sub.profile(), profiles::default_reader);
}

TEST(DdsRoundTrip, GivenBestEffortWriterAndReliableReader_WhenDiscovered_ThenTheyNeverMatch) {
  Participant sender(options("driver"));
  Participant receiver(options("listener"));
  Subscriber<EventPacketType> sub(
      receiver, "/evrace_test/mismatch", [](const auto&) {}, profiles::reliable_reader,
      QosLookup::fallback_only);
  Publisher<EventPacketType> pub(sender, "/evrace_test/mismatch", profiles::sensor_writer,
                                 QosLookup::fallback_only);
  // Discovery completes when the reader reports the incompatible writer.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (sub.incompatible_qos() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GE(sub.incompatible_qos(), 1u);
  EXPECT_EQ(pub.matched(), 0);
  EXPECT_EQ(sub.matched(), 0);
}

TEST(DdsRoundTrip, GivenNamespaceAndRemap_WhenPublishing_ThenTopicIsResolvedAndProfileFoundByName) {
  Participant driver(options("driver", "/drone1", {"raw:=/event_camera/events"}));
  Participant listener(options("listener"));
  Publisher<EventPacketType> pub(driver, "raw", profiles::reliable_writer);
  EXPECT_EQ(pub.topic(), "/event_camera/events");
  EXPECT_EQ(pub.profile(), "/event_camera/events");  // the topic's own profile wins
  Publisher<EventPacketType> other(driver, "status_like", profiles::default_writer);
  EXPECT_EQ(other.topic(), "/drone1/status_like");
  EXPECT_EQ(other.profile(), profiles::default_writer);
  EXPECT_EQ(other.dds()->get_topic()->get_name(), "rt/drone1/status_like");
  EXPECT_EQ(other.dds()->get_topic()->get_type_name(),
            "event_camera_msgs::msg::dds_::EventPacket_");

  Inbox<event_camera_msgs::msg::EventPacket> inbox;
  Subscriber<EventPacketType> sub(
      listener, "event_camera/events", [&](const auto& m) { inbox.push(m); },
      profiles::sensor_reader);
  ASSERT_TRUE(pub.wait_for_matched(1, 10s));
  ASSERT_TRUE(sub.wait_for_matched(1, 10s));
  ASSERT_TRUE(pub.publish(make_packet(9, 100)));
  ASSERT_TRUE(inbox.wait_for_count(1, 10s));
  std::lock_guard lock(inbox.mutex);
  EXPECT_EQ(inbox.items[0].seq(), 9u);
}

TEST(DdsRoundTrip, GivenTopicWithOtherType_WhenSecondEndpointCreated_ThenDdsError) {
  Participant p(options("driver"));
  Publisher<EventPacketType> a(p, "/evrace_test/typed", profiles::default_writer);
  EXPECT_THROW(Publisher<DiagnosticArrayType>(p, "/evrace_test/typed", profiles::default_writer),
               DdsError);
  EXPECT_THROW(Publisher<EventPacketType>(p, "/evrace_test/x", "no_such_profile"), DdsError);
}

TEST(DdsRoundTrip, GivenAMetaCallback_WhenSamplesArrive_ThenSourceAndReceptionStampsBracketTheTrip) {
  Participant sender(options("driver"));
  Participant receiver(options("listener"));
  struct Received {
    std::uint64_t seq;
    SampleMeta meta;
  };
  Inbox<Received> inbox;
  Subscriber<EventPacketType> sub(
      receiver, "/evrace_test/stamped",
      [&](event_camera_msgs::msg::EventPacket& m, const SampleMeta& meta) {
        inbox.push({m.seq(), meta});
      },
      profiles::reliable_reader, QosLookup::fallback_only);
  Publisher<EventPacketType> pub(sender, "/evrace_test/stamped", profiles::reliable_writer,
                                 QosLookup::fallback_only);
  ASSERT_TRUE(pub.wait_for_matched(1, 10s));
  ASSERT_TRUE(sub.wait_for_matched(1, 10s));
  std::vector<std::int64_t> before;
  for (std::uint64_t i = 0; i < 3; ++i) {
    before.push_back(now_ns());
    ASSERT_TRUE(pub.publish(make_packet(i, 1000)));
  }
  ASSERT_TRUE(inbox.wait_for_count(3, 10s));
  const std::int64_t after = now_ns();
  std::lock_guard lock(inbox.mutex);
  for (std::uint64_t i = 0; i < 3; ++i) {
    const Received& r = inbox.items[i];
    EXPECT_EQ(r.seq, i);
    // The writer stamps at write(), the reader at reception, both on the system clock; the
    // header stamp (2023) plays no part.
    EXPECT_GE(r.meta.source_timestamp_ns, before[i]) << "sample " << i;
    EXPECT_LE(r.meta.source_timestamp_ns, r.meta.reception_timestamp_ns) << "sample " << i;
    EXPECT_LE(r.meta.reception_timestamp_ns, after) << "sample " << i;
  }
  EXPECT_EQ(sub.received(), 3u);
}
