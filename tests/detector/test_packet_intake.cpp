// The live detector's subscription side without DDS: decoding by encoding, windows across
// packets, host-time stamps, seq gaps and restarts, unknown encodings (counted, no crash).
#include <gtest/gtest.h>

#include "detector_test_util.hpp"
#include "evrace/detector/packet_intake.hpp"

namespace evrace::detector {
namespace {

using test::make_packet;
using test::random_events;
constexpr events::Resolution kSensor{60, 50};

TEST(PacketIntake, GivenEvt3AndMonoPackets_WhenDecoded_ThenWindowsSpanPacketsWithHostStamps) {
  PacketIntake intake(1000, 50'000'000);
  const auto ev = random_events(2100, 60, 50, 1, 100);
  std::vector<WindowJob> jobs;
  const int64_t host0 = 1'700'000'000'000'000'000;
  for (uint64_t seq = 0; seq < 7; ++seq) {
    const std::vector<events::Event> part(ev.begin() + 300 * seq, ev.begin() + 300 * (seq + 1));
    // The driver's stamp: host time of the packet's first event.
    const int64_t stamp = host0 + (part.front().t_ns - ev.front().t_ns);
    intake.on_packet(make_packet(part, kSensor, seq, stamp, seq % 2 == 0 ? "evt3" : "mono"), jobs);
  }
  EXPECT_EQ(intake.counters().packets, 7u);
  EXPECT_EQ(intake.counters().events, 2100u);
  EXPECT_EQ(intake.counters().seq_gaps, 0u);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_TRUE(std::equal(jobs[1].events.begin(), jobs[1].events.end(), ev.begin() + 1000));
  EXPECT_EQ(jobs[1].stamp_ns, host0 + (ev[1999].t_ns - ev.front().t_ns));
  EXPECT_EQ(jobs[1].frame_id, "cam0");
  EXPECT_EQ(jobs[0].sensor, kSensor);
}

TEST(PacketIntake, GivenUnknownEncoding_WhenReceived_ThenCountedAndSequenceBroken) {
  PacketIntake intake(1000, 50'000'000);
  std::vector<WindowJob> jobs;
  intake.on_packet(make_packet(random_events(600, 60, 50, 2), kSensor, 0, 0), jobs);
  auto bad = make_packet({}, kSensor, 1, 0, "bayer_rggb8");
  bad.events(std::vector<uint8_t>(64, 0xab));
  intake.on_packet(bad, jobs);
  intake.on_packet(make_packet(random_events(600, 60, 50, 3, 600), kSensor, 2, 0), jobs);
  EXPECT_EQ(intake.counters().unknown_encoding, 1u);
  EXPECT_TRUE(jobs.empty());  // the 600 events before the bad packet were discarded
  EXPECT_EQ(intake.assembler().discarded_events, 600u);
}

TEST(PacketIntake, GivenGarbagePayload_WhenDecoded_ThenDropsCountedNoThrow) {
  PacketIntake intake(1000, 50'000'000);
  std::vector<WindowJob> jobs;
  auto msg = make_packet({}, kSensor, 0, 0, "evt3");
  std::vector<uint8_t> garbage(1001);
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<uint8_t>(i * 37 + 11);
  msg.events(garbage);
  EXPECT_NO_THROW(intake.on_packet(msg, jobs));
  EXPECT_GT(intake.counters().decode_drops, 0u);
}

TEST(PacketIntake, GivenSeqGoingBack_WhenReceived_ThenRestartCountedAndSequenceBroken) {
  PacketIntake intake(1000, 50'000'000);
  std::vector<WindowJob> jobs;
  intake.on_packet(make_packet(random_events(500, 60, 50, 4), kSensor, 10, 0), jobs);
  intake.on_packet(make_packet(random_events(1000, 60, 50, 5, 500), kSensor, 0, 0), jobs);
  EXPECT_EQ(intake.counters().seq_restarts, 1u);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].first_t_ns, 500 * 1000);
  EXPECT_TRUE(jobs[0].reset_before);
  EXPECT_EQ(intake.sequence_breaks(), 1u);
}

}  // namespace
}  // namespace evrace::detector
