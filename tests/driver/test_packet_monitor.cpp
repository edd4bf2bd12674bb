#include <gtest/gtest.h>

#include <algorithm>

#include "evrace/core/time_msg.hpp"
#include "evrace/driver/packet_message.hpp"
#include "evrace/driver/packet_monitor.hpp"
#include "test_helpers.hpp"

namespace evrace::driver {
namespace {

constexpr int64_t kStamp = 1'700'000'000'000'000'000;

event_camera_msgs::msg::EventPacket make_msg(uint64_t seq, const std::vector<int64_t>& times_us,
                                             const std::string& encoding = "mono") {
  PacketizerConfig config;
  config.period_ns = 1'000'000'000;
  config.encoding = events::Encoding::Mono;
  Packetizer packetizer(config);
  std::vector<Packet> packets;
  packetizer.push(test::events_at_us(times_us), packets);
  packetizer.flush(packets);
  Packet packet = packets.at(0);
  packet.seq = seq;
  PacketMeta meta;
  meta.encoding = encoding;
  meta.resolution = {240, 180};
  event_camera_msgs::msg::EventPacket msg;
  fill_message(packet, kStamp, meta, msg);
  return msg;
}

TEST(PacketMessage, GivenAPacket_WhenFilled_ThenFieldsFollowTheRosDriverConventions) {
  const auto msg = make_msg(7, {100, 200, 300});
  EXPECT_EQ(msg.seq(), 7U);
  EXPECT_EQ(msg.time_base(), 100'000U);  // mono: sensor time of the first event, ns
  EXPECT_EQ(core::from_time_msg(msg.header().stamp()), kStamp);
  EXPECT_EQ(msg.header().frame_id(), "event_camera");
  EXPECT_EQ(msg.width(), 240U);
  EXPECT_EQ(msg.height(), 180U);
  EXPECT_EQ(msg.encoding(), "mono");
  EXPECT_FALSE(msg.is_bigendian());
  EXPECT_EQ(msg.events().size(), 3U * 8U);
}

TEST(PacketMonitor, GivenMissingSeqNumbers_WhenPacketsArrive_ThenGapsAndRestartsAreCounted) {
  PacketMonitor monitor(true);
  for (uint64_t seq : {0U, 1U, 4U, 5U, 0U}) {
    monitor.on_packet(make_msg(seq, {10, 20}), kStamp + 2'000'000);
  }
  const MonitorTotals t = monitor.totals();
  EXPECT_EQ(t.packets, 5U);
  EXPECT_EQ(t.seq_gaps, 2U);  // 2 and 3
  EXPECT_EQ(t.seq_restarts, 1U);
  EXPECT_EQ(t.events, 10U);
  EXPECT_EQ(monitor.events().size(), 10U);
  const core::StatsSnapshot whole = monitor.take_whole(0);
  EXPECT_NEAR(whole.latency_p50_ms, 2.0, 1e-9);
  EXPECT_NEAR(whole.latency_p99_ms, 2.0, 1e-9);
}

TEST(PacketMonitor, GivenAnUnknownEncodingOrACorruptPayload_WhenReceived_ThenCountedNotDecoded) {
  PacketMonitor monitor;
  monitor.on_packet(make_msg(0, {10}, "trigger"), kStamp);
  auto truncated = make_msg(1, {10, 20, 30});
  truncated.events().resize(truncated.events().size() - 3);  // half an event
  monitor.on_packet(truncated, kStamp);
  const MonitorTotals t = monitor.totals();
  EXPECT_EQ(t.unknown_encoding, 1U);
  EXPECT_EQ(t.events, 2U);
  EXPECT_GE(t.decode_drops, 1U);
}

TEST(PacketMonitor, GivenEventsOnTheGate_WhenRendered_ThenThePictureHasTheRequestedShape) {
  std::vector<events::Event> events = test::events_at_us({1, 2, 3, 4});
  const std::string picture = render_ascii(events, {240, 180}, 20, 5);
  EXPECT_EQ(std::count(picture.begin(), picture.end(), '\n'), 5);
  EXPECT_NE(picture.find('@'), std::string::npos);  // the densest cell
  EXPECT_EQ(render_ascii(events, {}, 20, 5), "");
}

TEST(PacketMonitor, GivenSampleStamps_WhenPacketsArrive_ThenTransportLatencyIsReceptionMinusSource) {
  PacketMonitor monitor;
  // End to end 5 ms; the DDS stamps say 0.1, 0.2, 0.3 and 0.4 ms of it were transport.
  for (uint64_t seq = 0; seq < 4; ++seq) {
    const core::SampleMeta meta{kStamp + 4'000'000, kStamp + 4'000'000 + static_cast<int64_t>(seq + 1) * 100'000};
    monitor.on_packet(make_msg(seq, {10}), kStamp + 5'000'000, meta);
  }
  monitor.on_packet(make_msg(4, {10}), kStamp + 5'000'000);  // no stamps: end to end only
  const core::StatsSnapshot transport = monitor.take_transport_whole(0);
  EXPECT_EQ(transport.latency_samples, 4U);
  EXPECT_NEAR(transport.latency_p50_ms, 0.2, 1e-9);
  EXPECT_NEAR(transport.latency_p99_ms, 0.4, 1e-9);
  const core::StatsSnapshot whole = monitor.take_whole(0);
  EXPECT_EQ(whole.latency_samples, 5U);
  EXPECT_NEAR(whole.latency_p50_ms, 5.0, 1e-9);
  EXPECT_EQ(monitor.totals().packets, 5U);
  const std::string line = format_status(whole, transport, 0, 0);
  EXPECT_NE(line.find("latency p50 5.00 p99 5.00"), std::string::npos) << line;
  EXPECT_NE(line.find("transport p50 0.200 p99 0.400 ms"), std::string::npos) << line;
}

TEST(PacketMonitor, GivenKeepRecent_WhenMorePacketsArrive_ThenOnlyTheNewestEventsStayInOrder) {
  PacketMonitor monitor;
  monitor.keep_recent(3);
  monitor.on_packet(make_msg(0, {1, 2}), kStamp);
  monitor.on_packet(make_msg(1, {3, 4, 5, 6}), kStamp);
  std::vector<events::Event> recent = monitor.recent_events();
  ASSERT_EQ(recent.size(), 3U);
  EXPECT_EQ(recent[0].t_ns, 4'000);
  EXPECT_EQ(recent[2].t_ns, 6'000);
  monitor.on_packet(make_msg(2, {7}), kStamp);
  recent = monitor.recent_events();
  ASSERT_EQ(recent.size(), 3U);
  EXPECT_EQ(recent[0].t_ns, 5'000);
  EXPECT_EQ(recent[2].t_ns, 7'000);
}

}  // namespace
}  // namespace evrace::driver
