#include <gtest/gtest.h>

#include <stdexcept>

#include "evrace/driver/packetizer.hpp"
#include "test_helpers.hpp"

namespace evrace::driver {
namespace {

using test::decode_all;
using test::events_at_us;

PacketizerConfig by_time(int64_t period_us, events::Encoding encoding = events::Encoding::Mono) {
  PacketizerConfig c;
  c.period_ns = period_us * 1000;
  c.events_per_packet = 0;
  c.encoding = encoding;
  return c;
}

PacketizerConfig by_count(uint64_t n, events::Encoding encoding = events::Encoding::Mono) {
  PacketizerConfig c;
  c.period_ns = 0;
  c.events_per_packet = n;
  c.encoding = encoding;
  return c;
}

TEST(Packetizer, GivenTimeCut_WhenEventsCrossWindows_ThenOnePacketPerNonEmptyWindow) {
  Packetizer packetizer(by_time(1000));
  // windows [0,1000) [1000,2000) [2000,3000) empty [3000,4000) [4000,5000)
  const auto events = events_at_us({10, 500, 999, 1000, 1500, 4200});
  std::vector<Packet> out;
  packetizer.push(events, out);
  ASSERT_EQ(out.size(), 2U);  // the 4000 window is still open
  EXPECT_EQ(out[0].event_count, 3U);
  EXPECT_EQ(out[0].first_t_ns, 10'000);
  EXPECT_EQ(out[0].last_t_ns, 999'000);
  EXPECT_EQ(out[0].due_t_ns, 1'000'000);
  EXPECT_EQ(out[1].event_count, 2U);
  EXPECT_EQ(out[1].due_t_ns, 2'000'000);
  packetizer.flush(out);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[2].event_count, 1U);
  EXPECT_EQ(out[2].due_t_ns, 4'200'000);  // end of stream: due at its last event
  EXPECT_EQ(decode_all(out, events::Encoding::Mono), events);
}

TEST(Packetizer, GivenTimeCut_WhenFedInChunksOfOne_ThenSamePacketsAsOneChunk) {
  std::vector<int64_t> times;
  for (int64_t t = 0; t < 20'000; t += 7) {
    times.push_back(t);
  }
  const auto events = events_at_us(times);
  Packetizer whole(by_time(1000));
  Packetizer pieces(by_time(1000));
  std::vector<Packet> a;
  std::vector<Packet> b;
  whole.push(events, a);
  whole.flush(a);
  for (size_t i = 0; i < events.size(); i += 13) {
    const size_t n = std::min<size_t>(13, events.size() - i);
    pieces.push(std::span<const events::Event>(events).subspan(i, n), b);
  }
  pieces.flush(b);
  ASSERT_EQ(a.size(), 20U);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seq, i);
    EXPECT_EQ(b[i].seq, i);
    EXPECT_EQ(a[i].event_count, b[i].event_count);
    EXPECT_EQ(a[i].payload, b[i].payload);
    EXPECT_EQ(a[i].time_base_ns, b[i].time_base_ns);
  }
  EXPECT_EQ(decode_all(b, events::Encoding::Mono), events);
}

TEST(Packetizer, GivenCountCut_WhenChunksDoNotAlign_ThenPacketsHoldExactlyNEvents) {
  std::vector<int64_t> times;
  for (int64_t t = 0; t < 1050; ++t) {
    times.push_back(t);
  }
  const auto events = events_at_us(times);
  Packetizer packetizer(by_count(100));
  std::vector<Packet> out;
  for (size_t i = 0; i < events.size(); i += 37) {
    const size_t n = std::min<size_t>(37, events.size() - i);
    packetizer.push(std::span<const events::Event>(events).subspan(i, n), out);
  }
  EXPECT_EQ(out.size(), 10U);
  packetizer.flush(out);
  ASSERT_EQ(out.size(), 11U);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(out[i].event_count, 100U);
    EXPECT_EQ(out[i].seq, i);
    EXPECT_EQ(out[i].due_t_ns, out[i].last_t_ns);
  }
  EXPECT_EQ(out[10].event_count, 50U);
  EXPECT_EQ(decode_all(out, events::Encoding::Mono), events);
}

TEST(Packetizer, GivenEvt3_WhenPacketsAreDecodedInOrder_ThenEventsRoundTrip) {
  std::vector<int64_t> times;
  for (int64_t t = 0; t < 30'000; t += 3) {
    times.push_back(t);
  }
  const auto events = events_at_us(times);
  Packetizer packetizer(by_time(1000, events::Encoding::Evt3));
  std::vector<Packet> out;
  packetizer.push(events, out);
  packetizer.flush(out);
  EXPECT_EQ(out.size(), 30U);
  EXPECT_EQ(decode_all(out, events::Encoding::Evt3), events);
}

TEST(Packetizer, GivenTimeGoingBackwards_WhenPushed_ThenEventIsDroppedAndCounted) {
  Packetizer packetizer(by_time(1000));
  std::vector<Packet> out;
  auto events = events_at_us({100, 200, 150, 300});
  packetizer.push(events, out);
  packetizer.flush(out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].event_count, 3U);
  EXPECT_EQ(packetizer.stats().time_backwards, 1U);
  const auto decoded = decode_all(out, events::Encoding::Mono);
  ASSERT_EQ(decoded.size(), 3U);
  EXPECT_EQ(decoded[2].t_ns, 300'000);
}

TEST(Packetizer, GivenBadConfig_WhenConstructed_ThenInvalidArgumentNamesTheValues) {
  PacketizerConfig both = by_time(1000);
  both.events_per_packet = 10;
  EXPECT_THROW(Packetizer{both}, std::invalid_argument);
  PacketizerConfig none = by_time(0);
  try {
    Packetizer p{none};
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("events_per_packet"), std::string::npos) << e.what();
  }
  PacketizerConfig libcaer = by_time(1000, events::Encoding::Libcaer);
  EXPECT_THROW(Packetizer{libcaer}, std::invalid_argument);
}

}  // namespace
}  // namespace evrace::driver
