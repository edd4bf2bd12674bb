// libcaer decoder: field layout, time base and rollover, invalid and corrupt records.

#include <gtest/gtest.h>

#include "evrace/events/codec.hpp"

namespace evrace::events {
namespace {

void put(std::vector<uint8_t>& out, uint32_t valid, uint32_t p, uint32_t y, uint32_t x, int32_t ts) {
  const uint32_t data = valid | (p << 1) | (y << 2) | (x << 17);
  const auto t = static_cast<uint32_t>(ts);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(data >> (8 * i)));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(t >> (8 * i)));
}

std::vector<Event> decode(const std::vector<uint8_t>& payload, uint64_t time_base, DecodeStats& stats,
                          Resolution res = {240, 180}) {
  auto decoder = make_decoder(Encoding::Libcaer, res);
  std::vector<Event> out;
  stats = decoder->decode(payload, time_base, out);
  return out;
}

TEST(LibcaerDecoder, GivenValidEvents_WhenDecoded_ThenFieldsAndTimeBasePlusMicroseconds) {
  std::vector<uint8_t> payload;
  put(payload, 1, 1, 179, 239, 100);
  put(payload, 1, 0, 0, 0, 250);
  DecodeStats stats;
  const auto out = decode(payload, 5'000'000'000, stats);
  const std::vector<Event> expected = {{5'000'100'000, 239, 179, 1}, {5'000'250'000, 0, 0, 0}};
  EXPECT_EQ(out, expected);
  EXPECT_EQ(stats.events, 2U);
}

TEST(LibcaerDecoder, GivenTimestampDecreasesInsidePacket_WhenDecoded_ThenRolloverAdds2Pow31Us) {
  std::vector<uint8_t> payload;
  put(payload, 1, 1, 1, 1, 2'147'483'000);
  put(payload, 1, 1, 1, 2, 100);
  put(payload, 0, 1, 1, 3, 50);  // invalid, but its timestamp still rolls the counter over
  put(payload, 1, 1, 1, 4, 60);
  DecodeStats stats;
  const auto out = decode(payload, 0, stats);
  ASSERT_EQ(out.size(), 3U);
  constexpr int64_t kRollover = (int64_t{1} << 31) * 1000;
  EXPECT_EQ(out[0].t_ns, int64_t{2'147'483'000} * 1000);
  EXPECT_EQ(out[1].t_ns, kRollover + 100'000);
  EXPECT_EQ(out[2].t_ns, 2 * kRollover + 60'000);
  EXPECT_EQ(stats.invalid, 1U);
  EXPECT_EQ(stats.time_backwards, 0U);
}

TEST(LibcaerDecoder, GivenInvalidNegativeAndTruncatedRecords_WhenDecoded_ThenSkippedAndCounted) {
  std::vector<uint8_t> payload;
  put(payload, 0, 1, 1, 1, 10);
  put(payload, 1, 1, 1, 1, -7);
  put(payload, 1, 0, 2, 3, 20);
  payload.push_back(0xAB);
  payload.push_back(0xCD);
  DecodeStats stats;
  const auto out = decode(payload, 0, stats);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0], (Event{20'000, 3, 2, 0}));
  EXPECT_EQ(stats.invalid, 1U);
  EXPECT_EQ(stats.bad_words, 2U);  // the negative timestamp and the 2 trailing bytes
}

TEST(LibcaerDecoder, GivenCoordinatesOutsideResolution_WhenDecoded_ThenDroppedAndCounted) {
  std::vector<uint8_t> payload;
  put(payload, 1, 1, 180, 0, 1);
  put(payload, 1, 1, 0, 240, 2);
  put(payload, 1, 1, 0x7FFF, 0x7FFF, 3);
  put(payload, 1, 1, 5, 5, 4);
  DecodeStats stats;
  const auto out = decode(payload, 0, stats);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].x, 5);
  EXPECT_EQ(stats.out_of_range, 3U);
}

}  // namespace
}  // namespace evrace::events
